#!/usr/bin/env bash
# Study 1: which gain set tracks best? The published set, the three other public sets of the
# reference sheet and the three tunes (results/tuned/), each flown on the design model and on the
# nominal CrazyS plant (noise-free odometry, as the seed flew it), on the default tune's 8
# training plants (the nominal plant, the same with a Crazyflie's sensor noise, six perturbed
# copies with sensor noise and a 0-1 step control delay) and on the 16 held-out plants of every
# tune's validation: the validation stream, which no tune trains on (its first two plants are the
# nominal ones again, then 16 perturbed plants drawn like the training plants). Writes results/published_vs_tuned/:
# nominal_plants.csv (design and CrazyS), training_mean.csv and training_worst.csv (the 8 plants
# combined by mean and by worst), training_flights.csv and held_out_flights.csv (each flight),
# sets.png, summary.md, values.json. About 30 s.
set -euo pipefail
source "$(dirname "$0")/common.sh"
ensure_tuned_sets

out=results/published_vs_tuned
mkdir -p "$out"
sets="gains=published,public_95_6,public_100_5,public_90_10,default_tune=$DEFAULT_GAINS"
sets+=",nominal_tune=$NOMINAL_GAINS,robust_worst=$ROBUST_WORST_GAINS"

run "$QUADTUNE" sweep --overwrite --vary "$sets" --vary plant=design,crazys --threads "$THREADS" \
  "${REGENERATE[@]}" --out "$out/nominal_plants.csv"
for how in mean worst; do
  run "$QUADTUNE" sweep --overwrite --vary "$sets" --scenarios 8 --aggregate "$how" --threads "$THREADS" \
    "${REGENERATE[@]}" --out "$out/training_$how.csv"
done
run "$QUADTUNE" sweep --overwrite --vary "$sets" --scenarios 8 --per-scenario --threads "$THREADS" \
  "${REGENERATE[@]}" --out "$out/training_flights.csv"
run "$QUADTUNE" sweep --overwrite --vary "$sets" --scenarios 18 --scenario-stream validation --per-scenario \
  --threads "$THREADS" "${REGENERATE[@]}" --out "$out/held_out_flights.csv"
run "$PYTHON" "$STUDIES/plot/published_vs_tuned.py" "$out"
