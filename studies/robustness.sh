#!/usr/bin/env bash
# Study 4: how much mismatch does each set survive? The published set and the three tunes on the
# CrazyS plant (noise-free odometry, as the seed flew it), against
#   mass mismatch: the plant's mass 0.7 to 1.3 x the controller's (13 values, 5 % steps);
#   steady wind along x: 0 to 1 m/s (11 values), and finely 0 to 0.12 m/s (13 values), where the
#   flyable part lies: the rotor drag (0.73 N per m/s of airspeed at hover, against a weight of
#   0.26 N) needs more tilt than the rotors can hold; every set fails by 0.12 m/s.
# Writes results/robustness/: mass.csv, wind.csv, wind_fine.csv, robustness.png, summary.md.
# About 10 s on 2 cores.
set -euo pipefail
source "$(dirname "$0")/common.sh"
ensure_tuned_sets

out=results/robustness
mkdir -p "$out"
run "$QUADTUNE" sweep --overwrite --vary "$COMPARED_SETS" --vary mass-scale=0.7:1.3:13 --threads "$THREADS" \
  "${REGENERATE[@]}" --out "$out/mass.csv"
run "$QUADTUNE" sweep --overwrite --vary "$COMPARED_SETS" --vary wind-x=0:1:11 --threads "$THREADS" \
  "${REGENERATE[@]}" --out "$out/wind.csv"
run "$QUADTUNE" sweep --overwrite --vary "$COMPARED_SETS" --vary wind-x=0:0.12:13 --threads "$THREADS" \
  "${REGENERATE[@]}" --out "$out/wind_fine.csv"
run "$PYTHON" "$STUDIES/plot/robustness.py" "$out"
