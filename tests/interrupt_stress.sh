#!/bin/bash
# Interrupts `quadtune tune` at random moments (SIGINT, SIGTERM, sometimes twice, or SIGKILL),
# resumes it until it completes, and compares the files with an uninterrupted run: history.csv,
# best_gains.ini, config.ini and scenario.ini byte for byte, summary.json but for wall_time_s and
# threads. Not run by ctest (resume_test is the fast check).
# usage: tests/interrupt_stress.sh BINARY TRIALS MAX_DELAY_S [--kill] [tune options...]
# e.g.   tests/interrupt_stress.sh build/quadtune 20 0.5 --algo bobyqa --budget 300
if [[ "${1:-}" == "--help" || "${1:-}" == "-h" ]]; then sed -n '2,/^[^#]/s/^# \{0,1\}//p' "$0"; exit 0; fi
binary=$1 trials=$2 max_delay=$3
shift 3
signals=(INT TERM)
if [ "$1" = --kill ]; then signals=(KILL); shift; fi
options=(--plant design --hold 2 --waypoints '0,0,0,0; 1,0,0,0.3' --budget 400 --seed 5 "$@")
work=$(mktemp -d)
"$binary" tune "${options[@]}" --out "$work/reference" >/dev/null 2>&1 || exit 1
same() {
  for f in history.csv best_gains.ini config.ini scenario.ini; do
    cmp -s "$work/reference/$f" "$work/run/$f" || return 1
  done
  diff -q <(grep -v '"wall_time_s"\|"threads"' "$work/reference/summary.json") \
    <(grep -v '"wall_time_s"\|"threads"' "$work/run/summary.json") >/dev/null || return 1
  [ "$(ls "$work/run" | wc -l)" = 5 ]
}
failures=0
for trial in $(seq "$trials"); do
  rm -rf "$work/run"
  delay=$(awk -v m="$max_delay" -v s="$RANDOM" 'BEGIN { srand(s); printf "%.4f", rand() * m }')
  signal=${signals[$((RANDOM % ${#signals[@]}))]}
  "$binary" tune "${options[@]}" --out "$work/run" --checkpoint-seconds 0.0$((RANDOM % 5)) \
    >/dev/null 2>&1 &
  pid=$!
  sleep "$delay"
  kill -"$signal" $pid 2>/dev/null
  [ $((RANDOM % 3)) = 0 ] && kill -"$signal" $pid 2>/dev/null
  wait $pid
  code=$?
  resumed=none
  for attempt in 1 2 3; do
    "$binary" tune --resume "$work/run" >/dev/null 2>"$work/err"
    resumed=$?
    [ $resumed = 0 ] && break
  done
  if [ $resumed = 0 ] && same; then
    result=same
  elif [ ! -e "$work/run" ] && grep -q "nothing to resume" "$work/err"; then
    result="not started (the signal came before main)"
  else
    result=DIFFERENT
    failures=$((failures + 1))
  fi
  echo "trial $trial: SIG$signal after $delay s, exit $code, resume exit $resumed: $result" \
    "$(head -c 200 "$work/err")"
done
rm -rf "$work"
echo "$failures of $trials trials differ"
[ $failures = 0 ]
