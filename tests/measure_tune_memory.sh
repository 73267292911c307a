#!/bin/sh
# Peak resident set of `quadtune tune` for growing budgets on a short flight (1 s on the design
# plant), to check that memory stays flat however long the run. Not run by ctest (memory_test is
# the fast check); usage: tests/measure_tune_memory.sh [build/quadtune] [algorithm] [budgets...]
set -e
if [ "${1:-}" = "--help" ] || [ "${1:-}" = "-h" ]; then sed -n '2,/^[^#]/s/^# \{0,1\}//p' "$0"; exit 0; fi
binary=${1:-build/quadtune}
algorithm=${2:-cmaes}
shift 2 2>/dev/null || shift $#
budgets=${*:-2000 20000 200000}
out=$(mktemp -d)
for budget in $budgets; do
  /usr/bin/time -f "$algorithm budget $budget: peak RSS %M kB, %e s" "$binary" tune \
    --algo "$algorithm" --budget "$budget" --plant design --hold 0 \
    --waypoints '0,0,0,0; 1,0,0,0.3' --out "$out/run" >/dev/null
  rm -rf "$out/run"
done
rmdir "$out"
