#!/usr/bin/env bash
# Study 1: which gain set tracks best? The published set, the three other public sets of the
# reference sheet and the three tunes (results/tuned/), each flown on the design model, on the
# CrazyS plant and on 8 perturbed CrazyS plants (the robust tunes' scenario set), all with the
# tune's odometry noise. Writes results/published_vs_tuned/: nominal_plants.csv (design and
# CrazyS), perturbed_mean.csv and perturbed_worst.csv (the 8 plants combined by mean and by
# worst), perturbed_flights.csv (each of the 8 flights), sets.png, summary.md. About 15 s.
set -euo pipefail
source "$(dirname "$0")/common.sh"
ensure_tuned_sets

out=results/published_vs_tuned
mkdir -p "$out"
sets="gains=published,public_95_6,public_100_5,public_90_10,nominal_tune=$NOMINAL_GAINS"
sets+=",robust_worst=$ROBUST_WORST_GAINS,robust_mean=$ROBUST_MEAN_GAINS"

run "$QUADTUNE" sweep --vary "$sets" --vary plant=design,crazys --threads "$THREADS" \
  "${REGENERATE[@]}" --out "$out/nominal_plants.csv"
for how in mean worst; do
  run "$QUADTUNE" sweep --vary "$sets" --scenarios 8 --aggregate "$how" --threads "$THREADS" \
    "${REGENERATE[@]}" --out "$out/perturbed_$how.csv"
done
run "$QUADTUNE" sweep --vary "$sets" --scenarios 8 --per-scenario --threads "$THREADS" \
  "${REGENERATE[@]}" --out "$out/perturbed_flights.csv"
run "$PYTHON" "$STUDIES/plot/published_vs_tuned.py" "$out"
