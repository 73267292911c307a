#!/usr/bin/env bash
# scripts/plot_trace.py on a short trace that quadtune simulate writes: it must draw its five
# figures from the trace alone. Skipped (exit 77) where Debian's python3 lacks matplotlib or numpy
# (scripts/setup.sh installs them).
# usage: tests/plot_trace_check.sh QUADTUNE_BINARY PLOT_SCRIPT
set -euo pipefail
binary=$1 script=$2
python=/usr/bin/python3
if ! "$python" -c 'import matplotlib, numpy' 2>/dev/null; then
  echo "plot_trace_check: skipped: $python lacks matplotlib or numpy (scripts/setup.sh)"
  exit 77
fi
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
"$binary" simulate --hold 0.5 --waypoints '0,0,0,0; 1,0,0,0.3; 2,0.2,0,0.3' \
  --trace "$work/my flight.csv" > /dev/null
# Nothing else in the folder: the trace is all the script may read.
"$python" "$script" "$work/my flight.csv"
for figure in positions attitudes rotors errors path3d; do
  file="$work/my flight/$figure.png"
  if [[ ! -s $file ]] || [[ "$(head -c 8 "$file" | od -An -tx1 | tr -d ' \n')" != 89504e470d0a1a0a ]]; then
    echo "plot_trace_check: $figure.png missing or not a PNG" >&2
    exit 1
  fi
done
# Not a trace: a clear message and exit 1, no traceback.
echo "kp = 40" > "$work/gains.ini"
if "$python" "$script" "$work/gains.ini" 2> "$work/err"; then
  echo "plot_trace_check: a gains file was accepted as a trace" >&2
  exit 1
fi
grep -q "not a quadtune trace" "$work/err" && ! grep -q Traceback "$work/err"
echo "plot_trace_check: five figures drawn"
