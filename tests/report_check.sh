#!/usr/bin/env bash
# report.html of a tune or pareto folder (apps/quadtune/run_report.h), on small runs of the design plant.
#   page:   tune writes the page at its end (not with --plot false, nor when interrupted, but
#           once resumed to its end); `quadtune report DIR` writes the same bytes again; the page
#           is under 3 MB and refers to nothing outside itself; it holds the four figures, a table
#           row per validation case with a failed flight's cells marked "fail" (as many as
#           validation.csv has failed flights), the gains and the re-fly commands, and each
#           command runs; pareto writes its page too, with front.png as a fifth figure, a row per
#           front point and its own re-fly commands, and `quadtune report` writes it again; bad
#           input to `quadtune report` exits 2 with a message; identify writes its fit's page
#           beside --out (three figures, a row per fitted parameter, the plant file's fate and
#           commands that run), a page that names the mismatch where the plant file is refused,
#           and none with --report none. Skipped (exit 77) where /usr/bin/python3 lacks
#           matplotlib.
#   render: headless Chromium (Debian's chromium) loads the page with no console message, every
#           figure decoded (the page's own script sets data-figures="drawn N" on <body>), and takes
#           a screenshot, kept in ARTEFACTS with the page; the pareto and identify pages
#           likewise. A planted page
#           with a console error and a broken figure must be caught by both checks first. Skipped
#           (exit 77) without chromium or matplotlib.
# usage: tests/report_check.sh QUADTUNE_BINARY page|render ARTEFACTS
set -euo pipefail
binary=$(realpath "$1") mode=$2 artefacts=$3
fail() {
  echo "report_check: $*" >&2
  exit 1
}
if ! /usr/bin/python3 -c 'import matplotlib, numpy' 2>/dev/null; then
  echo "report_check: skipped: /usr/bin/python3 lacks matplotlib or numpy (scripts/setup.sh)"
  exit 77
fi
chromium=$(command -v chromium || true)
if [[ $mode == render && -z $chromium ]]; then
  echo "report_check: skipped: no chromium (scripts/setup.sh installs it)"
  exit 77
fi
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
run="$work/my run"
# One training plant, two held-out plants, the held-out trajectories and wide plants of every
# validation: seconds, with cases that fail.
tune=(tune --plant design --hold 2 --waypoints '0,0,0,0; 1,0.3,0.2,0.3' --seed 11 --scenarios 1
      --validation-plants 2 --budget 40)
# Three front points.
pareto=(pareto --plant design --hold 2 --waypoints '0,0,0,0; 1,0.3,0.2,0.3' --scenarios 1
        --population 8 --generations 2 --validation-plants 2)
# A record of a vehicle 10 % heavier than the CrazyS model, and one 30 % lighter in inertia, each
# 3 s long; mass and inertia fitted from the first (seconds), mass alone from the second (a
# mismatch: the inertia is wrong).
record() {
  "$binary" simulate --hold 2 --waypoints '0,0,0,0; 1,0.3,0.2,0.3' "$@" > /dev/null ||
    fail "simulate $* failed"
}

if [[ $mode == page ]]; then
  out=$("$binary" "${tune[@]}" --out "$run") || fail "tune failed: $out"
  page="$run/report.html"
  [[ -s $page ]] || fail "tune wrote no report.html: $out"
  grep -q "report.html" <<< "$(grep '^wrote ' <<< "$out")" || fail "tune did not list report.html"
  cp "$page" "$work/from_tune.html"
  out=$("$binary" report "$run") || fail "quadtune report failed: $out"
  grep -q "^wrote $run/report.html" <<< "$out" || fail "report printed: $out"
  cmp -s "$page" "$work/from_tune.html" || fail "report and tune wrote different pages"

  bytes=$(stat -c %s "$page")
  ((bytes < 3000000)) || fail "report.html is $bytes bytes, over 3 MB"
  ! grep -Eqi '(src|href)="?(https?:)?//' "$page" || fail "report.html refers to the network"
  figures=$(grep -o '<img class="figure"' "$page" | wc -l)
  ((figures == 4)) || fail "$figures figures where the page has 4"
  # A failed flight is a case's five cells of one set, each marked.
  failed=$(awk -F, '/^#/ { next }
                    !header { for (i = 1; i <= NF; i++) if ($i == "status") s = i
                              header = 1; next }
                    $s != "ok" { n++ } END { print n + 0 }' "$run/validation.csv")
  marked=$(grep -o '<td class="fail">' "$page" | wc -l)
  ((marked == 5 * failed)) || fail "$marked cells marked fail for $failed failed flights"
  ((failed > 0)) || fail "no validation case failed: the red cells went untested"
  cases=$(awk '/^#/ || !n++ { next } { print }' "$run/validation.csv" | wc -l)
  rows=$(grep -c '^<tr><td>' "$page")
  ((rows == cases / 2)) || fail "$rows case rows for $cases validation rows (two sets a case)"
  for text in "Out of distribution" "<th>gain</th>" "kp" \
              "quadtune sweep --config validation.ini"; do
    grep -qF "$text" "$page" || fail "report.html lacks '$text'"
  done
  # Each re-fly command as the page prints it (&#x27; is the page's escaped quote).
  sed -n 's/^<pre>\(.*\)<\/pre>$/\1/p' "$page" | sed "s/&#x27;/'/g; s/&amp;/\&/g" |
    grep -v '^quadtune tune ' | sed "s#\(^\|&& \)quadtune #\1'$binary' #" > "$work/commands"
  (($(wc -l < "$work/commands") == 4)) || fail "re-fly commands: $(cat "$work/commands")"
  while read -r command; do
    bash -c "$command" > "$work/command.out" 2>&1 ||
      fail "re-fly '$command': $(cat "$work/command.out")"
  done < "$work/commands"

  # An interrupted run writes no page; resumed, it writes the page at its end.
  status=0
  "$binary" "${tune[@]}" --out "$work/stopped" --checkpoint-seconds 0 --test-interrupt-after 10 \
    > /dev/null 2>&1 || status=$?
  ((status == 130)) || fail "the interrupted tune exited $status"
  [[ ! -e $work/stopped/report.html ]] || fail "an interrupted tune wrote report.html"
  "$binary" tune --resume "$work/stopped" > /dev/null 2>&1 || fail "the resumed tune failed"
  [[ -s $work/stopped/report.html ]] || fail "the resumed tune wrote no report.html"

  out=$("$binary" "${tune[@]}" --out "$work/quiet" --plot false) || fail "tune --plot false: $out"
  [[ ! -e $work/quiet/report.html ]] || fail "tune --plot false wrote report.html"
  grep -q "report.html: not written (--plot false)" <<< "$out" || fail "no note: $out"

  # A pareto run's page: its flights, convergence and front.png, and a row per front point.
  out=$("$binary" "${pareto[@]}" --out "$work/front") || fail "pareto failed: $out"
  page="$work/front/report.html"
  [[ -s $page ]] || fail "pareto wrote no report.html: $out"
  cp "$page" "$work/from_pareto.html"
  "$binary" report "$work/front" > /dev/null || fail "quadtune report on a pareto folder failed"
  cmp -s "$page" "$work/from_pareto.html" || fail "report and pareto wrote different pages"
  figures=$(grep -o '<img class="figure"' "$page" | wc -l)
  ((figures == 5)) || fail "$figures figures where the pareto page has 5"
  points=$(awk '/^#/ || !n++ { next } { print }' "$work/front/front.csv" | wc -l)
  rows=$(grep -c '^<tr[^>]*><td>' "$page")
  ((rows == points)) || fail "$rows rows for $points front points"
  for text in "quadtune pareto: front" "--gains knee.ini" "quadtune pareto --pick"; do
    grep -qF -- "$text" "$page" || fail "the pareto page lacks '$text'"
  done
  out=$("$binary" "${pareto[@]}" --out "$work/front_quiet" --plot false) || fail "pareto: $out"
  [[ ! -e $work/front_quiet/report.html ]] || fail "pareto --plot false wrote report.html"

  # Bad input: exit 2 and a message naming the problem.
  mkdir "$work/empty"
  for args in "" "'$work/nowhere'" "'$work/empty'" "'$run' '$run'"; do
    status=0
    eval "'$binary' report $args" > /dev/null 2> "$work/err" || status=$?
    ((status == 2)) || fail "report $args exited $status: $(cat "$work/err")"
    grep -q "quadtune report: error: " "$work/err" || fail "report $args: $(cat "$work/err")"
  done
  grep -q "holds no tune or pareto run: history.csv is missing" \
    <<< "$("$binary" report "$work/empty" 2>&1)" || fail "an empty folder's message"

  # An identify fit's page, beside the plant file.
  record --mass-scale 1.1 --trace "$work/heavy.csv"
  out=$("$binary" identify --trace "$work/heavy.csv" --fit mass,inertia --out "$work/heavy.ini") ||
    fail "identify failed: $out"
  page="$work/heavy.html"
  grep -qx "report: $page" <<< "$out" || fail "identify did not name its page: $out"
  ((figures = $(grep -o '<img class="figure"' "$page" | wc -l), figures == 3)) ||
    fail "$figures figures where the identify page has 3"
  for text in "<td>mass</td>" "<td>inertia-xx</td>" "<td>inertia-zz</td>" "written: $work/heavy.ini" \
              "Each window's prediction" "quadtune identify --trace"; do
    grep -qF -- "$text" "$page" || fail "the identify page lacks '$text'"
  done
  sed -n 's/^<pre>\(.*\)<\/pre>$/\1/p' "$page" | sed "s/&#x27;/'/g; s/&amp;/\&/g" |
    grep -v '^quadtune tune ' | sed "s#^quadtune #'$binary' #" > "$work/commands"
  (($(wc -l < "$work/commands") == 1)) || fail "identify's commands: $(cat "$work/commands")"
  bash "$work/commands" > "$work/command.out" 2>&1 ||
    fail "identify's command '$(cat "$work/commands")': $(cat "$work/command.out")"
  # A fit that does not explain its record: no plant file, a page that says why.
  record --inertia-scale 0.7 --trace "$work/light.csv"
  ! "$binary" identify --trace "$work/light.csv" --fit mass --out "$work/light.ini" \
    > /dev/null 2>&1 || fail "identify wrote a plant that does not match its record"
  [[ ! -e $work/light.ini ]] || fail "a mismatched fit's plant file was written"
  for text in "Model mismatch" "not written: the fitted plant does not match the record"; do
    grep -qF "$text" "$work/light.html" || fail "the mismatched fit's page lacks '$text'"
  done
  "$binary" identify --trace "$work/heavy.csv" --fit mass --out "$work/quiet.ini" --report none \
    > /dev/null || fail "identify --report none failed"
  # A file of the user's own where the default page would go is refused, not replaced.
  echo "mine" > "$work/mine.html"
  ! "$binary" identify --trace "$work/heavy.csv" --fit mass --out "$work/mine.ini" \
    > /dev/null 2>&1 || fail "identify replaced a file that is not its page"
  [[ $(cat "$work/mine.html") == mine && ! -e $work/mine.ini ]] || fail "mine.html was touched"
  [[ ! -e $work/quiet.html ]] || fail "identify --report none wrote a page"
  echo "report_check: page of $bytes bytes, $figures figures, $failed failed flights marked"
  exit 0
fi

[[ $mode == render ]] || fail "mode $mode: page or render"
# Renders `file` into $work/dom.html, its console into $work/console.txt.
render() {
  "$chromium" --headless --no-sandbox --disable-gpu --user-data-dir="$work/profile" \
    --enable-logging=stderr --v=0 --virtual-time-budget=10000 --dump-dom "file://$1" \
    > "$work/dom.html" 2> "$work/log.txt" ||
    fail "chromium failed on $1: $(tail -3 "$work/log.txt")"
  grep ':CONSOLE' "$work/log.txt" > "$work/console.txt" || true
}
# The checks must catch a page that is broken.
cat > "$work/planted.html" <<'EOF'
<!DOCTYPE html><html><head><meta charset="utf-8"></head><body>
<img class="figure" alt="" src="data:image/png;base64,AAAA">
<script>console.error("planted");
window.addEventListener("load", function () {
  var figures = document.querySelectorAll("img.figure"), missing = 0;
  figures.forEach(function (f) { if (!f.complete || f.naturalWidth === 0) missing++; });
  document.body.dataset.figures = missing === 0 ? "drawn " + figures.length : "missing " + missing;
});</script></body></html>
EOF
render "$work/planted.html"
grep -q 'data-figures="missing 1"' "$work/dom.html" || fail "a broken figure went unseen"
grep -q 'planted' "$work/console.txt" || fail "a console error went unseen: $(cat "$work/log.txt")"

out=$("$binary" "${tune[@]}" --out "$run") || fail "tune failed: $out"
page="$run/report.html"
[[ -s $page ]] || fail "tune wrote no report.html: $out"
out=$("$binary" "${pareto[@]}" --out "$work/front") || fail "pareto failed: $out"
[[ -s $work/front/report.html ]] || fail "pareto wrote no report.html: $out"
mkdir -p "$artefacts"
# Renders the page of folder $1, checks it, and keeps it and its screenshot as $2.{html,png}.
check_page() {
  local page=$1/report.html figures
  figures=$(grep -o '<img class="figure"' "$page" | wc -l)
  render "$page"
  [[ ! -s $work/console.txt ]] || fail "$page: console messages: $(cat "$work/console.txt")"
  grep -q "<body data-figures=\"drawn $figures\"" "$work/dom.html" ||
    fail "$page: not every figure was drawn: $(grep -o '<body[^>]*>' "$work/dom.html")"
  rm -f "$artefacts/$2.png"
  "$chromium" --headless --no-sandbox --disable-gpu --user-data-dir="$work/profile" \
    --hide-scrollbars --window-size=1200,6000 --screenshot="$artefacts/$2.png" "file://$page" \
    > /dev/null 2>&1 || fail "chromium took no screenshot of $page"
  [[ "$(head -c 8 "$artefacts/$2.png" | od -An -tx1 | tr -d ' \n')" == 89504e470d0a1a0a ]] ||
    fail "the screenshot of $page is not a PNG"
  cp "$page" "$artefacts/$2.html"
  echo "report_check: $2 rendered with $figures figures drawn, no console message;" \
    "screenshot $artefacts/$2.png"
}
record --mass-scale 1.1 --trace "$work/heavy.csv"
mkdir "$work/fit"
"$binary" identify --trace "$work/heavy.csv" --fit mass,inertia --out "$work/fit/plant.ini" \
  --report "$work/fit/report.html" > /dev/null || fail "identify failed"
check_page "$run" report
check_page "$work/front" pareto_report
check_page "$work/fit" identify_report
