#!/usr/bin/env bash
# Study 6: how slow may the controller run? The published set and the three tunes (tuned at
# 1000 Hz) on the CrazyS plant (noise-free odometry, as the seed flew it), at 1000, 500, 250 and
# 100 Hz and, to see the trend, 200, 125 and 50 Hz (zero-order hold between updates; the plant
# still steps at 1 ms), against tracking and saturation. Writes results/control_rate/: control_rate.csv,
# control_rate.png, summary.md. About 5 s.
set -euo pipefail
source "$(dirname "$0")/common.sh"
ensure_tuned_sets

out=results/control_rate
mkdir -p "$out"
run "$QUADTUNE" sweep --overwrite --vary "$COMPARED_SETS" --vary control-rate=1000,500,250,200,125,100,50 \
  --threads "$THREADS" "${REGENERATE[@]}" --out "$out/control_rate.csv"
run "$PYTHON" "$STUDIES/plot/control_rate.py" "$out"
