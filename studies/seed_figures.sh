#!/usr/bin/env bash
# Study 2: the seed paper's figures for the published set and the nominal tune: the 3-D path
# over the reference, positions and attitudes over their desired values, rotor speeds against
# the 2618 rad/s limit. Both fly the scenario the nominal tune was tuned on
# (results/tuned/nominal/scenario.ini: CrazyS plant, odometry noise, seed 0). The full 1 kHz
# traces go to runs/studies/seed_figures/; results/seed_figures/ gets metrics.csv, the traces
# downsampled to 20 Hz (trace_<set>_20hz.csv), path3d.png, positions.png, attitudes.png,
# rotors.png and summary.md. About 5 s.
set -euo pipefail
source "$(dirname "$0")/common.sh"
ensure_tuned_sets

out=results/seed_figures
scratch=$SCRATCH/seed_figures
scenario=results/tuned/nominal/scenario.ini
mkdir -p "$out" "$scratch"

run "$QUADTUNE" sweep --config "$scenario" --vary "gains=published,nominal_tune=$NOMINAL_GAINS" \
  --threads "$THREADS" "${REGENERATE[@]}" --out "$out/metrics.csv"
for set in published nominal_tune; do
  gains=published
  [[ $set == nominal_tune ]] && gains=$NOMINAL_GAINS
  run "$QUADTUNE" simulate --config "$scenario" --gains "$gains" --trace "$scratch/$set.csv" \
    > /dev/null
done
run "$PYTHON" "$STUDIES/plot/seed_figures.py" "$out" "$scratch" published nominal_tune
