#!/usr/bin/env bash
# Study 3: what does the boundary layer buy? The roll/pitch layer b2 = b3 and the z layer b1,
# each swept from 0.01 to 100 (21 values, five a decade) around the published set and the default
# tune, on the nominal CrazyS plant with a Crazyflie's sensor noise and without noise (as the
# seed flew it), against chattering and tracking error. Writes results/boundary_layer/:
# b_roll_pitch.csv, b_z.csv (the noisy flights), b_roll_pitch_noise_free.csv,
# b_z_noise_free.csv, boundary_layer.png, summary.md, values.json. About 15 s.
set -euo pipefail
source "$(dirname "$0")/common.sh"
ensure_tuned_sets

out=results/boundary_layer
mkdir -p "$out"
sets="gains=published,default_tune=$DEFAULT_GAINS"
for axis in roll_pitch z; do
  layer=b2+b3
  [[ $axis == z ]] && layer=b1
  run "$QUADTUNE" sweep --overwrite --vary "$sets" --vary "$layer=0.01:100:21" --log "$layer" \
    "${SENSOR_NOISE[@]}" --threads "$THREADS" "${REGENERATE[@]}" --out "$out/b_$axis.csv"
  run "$QUADTUNE" sweep --overwrite --vary "$sets" --vary "$layer=0.01:100:21" --log "$layer" \
    --threads "$THREADS" "${REGENERATE[@]}" --out "$out/b_${axis}_noise_free.csv"
done
run "$PYTHON" "$STUDIES/plot/boundary_layer.py" "$out"
