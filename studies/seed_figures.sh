#!/usr/bin/env bash
# Study 2: the seed paper's figures for the published set and the default tune: the 3-D path
# over the reference, positions and attitudes over their desired values with the commanded tilt
# against the constraint's limits, rotor speeds against the 2618 rad/s limit. Both fly the
# nominal CrazyS plant as the seed flew it (noise-free odometry; results/tuned/default/
# scenario.ini, the default tune's scenario 0). The full 1 kHz traces go to
# runs/studies/seed_figures/; results/seed_figures/ gets metrics.csv, the traces downsampled to
# 20 Hz (trace_<set>_20hz.csv), path3d.png, positions.png, attitudes.png, rotors.png, summary.md
# and values.json. About 5 s.
set -euo pipefail
source "$(dirname "$0")/common.sh"
ensure_tuned_sets

out=results/seed_figures
scratch=$SCRATCH/seed_figures
scenario=results/tuned/default/scenario.ini
mkdir -p "$out" "$scratch"

run "$QUADTUNE" sweep --overwrite --config "$scenario" --vary "gains=published,default_tune=$DEFAULT_GAINS" \
  --threads "$THREADS" "${REGENERATE[@]}" --out "$out/metrics.csv"
# The published set as the tune flew it, on the seed's structure: the options scenario.ini's
# second line gives after --gains published (the sweep's gains axis flies it so by itself).
read -r -a as_tuned <<< "$(sed -n 's/^# the tune.s published set: .*--gains published //p' "$scenario")"
for set in published default_tune; do
  if [[ $set == default_tune ]]; then
    args=(--gains "$DEFAULT_GAINS")
  else
    args=(--gains published "${as_tuned[@]}")
  fi
  run "$QUADTUNE" simulate --overwrite --config "$scenario" "${args[@]}" --trace "$scratch/$set.csv" \
    > /dev/null
done
run "$PYTHON" "$STUDIES/plot/seed_figures.py" "$out" "$scratch" published default_tune
