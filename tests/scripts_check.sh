#!/usr/bin/env bash
# The scripts a user runs, without running them: each answers --help with its header and runs
# nothing (cmake, mpirun, apt-get, dpkg-query and sudo are stand-ins here that record a call);
# scripts/plot_front.py answers --help, and a folder that holds no pareto run, with its usage and
# exit 2, never a traceback (scripts/report.py likewise for a tune run); a study uses
# build/quadtune as it is, building it only with BUILD=1.
# usage: tests/scripts_check.sh SOURCE_DIR PYTHON
set -euo pipefail
source_dir=$1 python=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fail() {
  echo "scripts_check: $*" >&2
  exit 1
}
mkdir "$work/bin"
for tool in cmake mpirun apt-get dpkg-query sudo; do
  printf '#!/bin/sh\ntouch "%s/ran_%s"\nexit 1\n' "$work" "$tool" > "$work/bin/$tool"
  chmod +x "$work/bin/$tool"
done
export PATH="$work/bin:$PATH"
unset QUADTUNE BUILD

for script in "$source_dir"/studies/*.sh "$source_dir"/scripts/setup.sh \
              "$source_dir"/scripts/sanitize.sh "$source_dir"/scripts/bench_record.sh \
              "$source_dir"/bench/mpi_scaling.sh "$source_dir"/tests/interrupt_stress.sh \
              "$source_dir"/tests/measure_tune_memory.sh; do
  [[ $script == */common.sh ]] && continue
  name=${script#"$source_dir"/}
  status=0
  out=$(timeout 20 bash "$script" --help 2> "$work/err") || status=$?
  ((status == 0)) || fail "$name --help exited $status: $(cat "$work/err")"
  [[ -n $out ]] || fail "$name --help printed nothing"
  ran=$(ls "$work" | grep '^ran_' || true)
  [[ -z $ran ]] || fail "$name --help ran ${ran//ran_/}"
done

for script in bench_report.py; do
  "$python" "$source_dir/scripts/$script" --help | grep -q "^usage: " || fail "$script --help printed no usage"
done

plot_front=$source_dir/scripts/plot_front.py
help=$("$python" "$plot_front" --help) || fail "plot_front.py --help failed"
grep -q "^usage: " <<< "$help" || fail "plot_front.py --help printed no usage"
mkdir "$work/tune_folder"
echo '{"status": "complete"}' > "$work/tune_folder/summary.json"
for folder in "$work/tune_folder" "$work/no_such_folder"; do
  status=0
  "$python" "$plot_front" "$folder" > /dev/null 2> "$work/err" || status=$?
  ((status == 2)) || fail "plot_front.py $folder exited $status: $(cat "$work/err")"
  grep -q "must be the folder of a quadtune pareto run" "$work/err" ||
    fail "plot_front.py $folder: $(cat "$work/err")"
  ! grep -q Traceback "$work/err" || fail "plot_front.py $folder: a traceback"
done

report=$source_dir/scripts/report.py
help=$("$python" "$report" --help) || fail "report.py --help failed"
grep -q "^usage: " <<< "$help" || fail "report.py --help printed no usage"
for folder in "$work/tune_folder" "$work/no_such_folder"; do
  status=0
  "$python" "$report" "$folder" --tuned t.csv --published p.csv --out "$work/r.html" \
    > /dev/null 2> "$work/err" || status=$?
  ((status == 2)) || fail "report.py $folder exited $status: $(cat "$work/err")"
  grep -q "must be the folder of a quadtune tune or pareto run" "$work/err" ||
    fail "report.py $folder: $(cat "$work/err")"
  ! grep -q Traceback "$work/err" || fail "report.py $folder: a traceback"
done

# A study in a tree of its own: common.sh and a script that prints the binary it would use.
mkdir -p "$work/tree/studies"
cp "$source_dir/studies/common.sh" "$work/tree/studies/"
printf '#!/usr/bin/env bash\nsource "$(dirname "$0")/common.sh"\necho "$QUADTUNE"\n' \
  > "$work/tree/studies/probe.sh"
export PYTHON=true  # Stands in for an interpreter with matplotlib.
status=0
bash "$work/tree/studies/probe.sh" > /dev/null 2> "$work/err" || status=$?
((status == 1)) && grep -q "no build/quadtune; build it" "$work/err" ||
  fail "a study without build/quadtune: exit $status: $(cat "$work/err")"
[[ ! -e $work/ran_cmake ]] || fail "a study built build/ without BUILD=1"
mkdir "$work/tree/build"
printf '#!/bin/sh\necho "quadtune 0.1.0 (0123456789ab)"\n' > "$work/tree/build/quadtune"
chmod +x "$work/tree/build/quadtune"
[[ $(bash "$work/tree/studies/probe.sh" 2> "$work/err") == build/quadtune ]] ||
  fail "a study did not use build/quadtune: $(cat "$work/err")"
[[ ! -e $work/ran_cmake ]] || fail "a study rebuilt build/ without BUILD=1"
BUILD=1 bash "$work/tree/studies/probe.sh" > /dev/null 2>&1 || true
[[ -e $work/ran_cmake ]] || fail "BUILD=1 did not build"
echo "scripts_check: every script answers --help and runs nothing; studies rebuild only with BUILD=1"
