#!/usr/bin/env bash
# The default tune on six seeds, into results/default_seeds/: `quadtune tune --seed S` for
# S = 0..5 (the README's main job on other random streams: CMA-ES's draws, and the training and
# held-out plants with their sensor noise), each best set re-flown on the nominal plant
# (noise-free, as the seed flew it) for its heading error. summary.md is the table of the main
# README's "Measured, six seeds", values.json its ranges. The tune folders are in
# runs/studies/default_seeds/; a tune is skipped when its folder holds the result of the same
# arguments from the same clean revision (FORCE=1 reruns it). 96000 rollouts.
set -euo pipefail
source "$(dirname "$0")/common.sh"

revision=$("$QUADTUNE" --version)
dir=results/default_seeds scratch=$SCRATCH/default_seeds
mkdir -p "$dir" "$scratch"
for seed in 0 1 2 3 4 5; do
  out=$scratch/seed_$seed
  key="quadtune tune --seed $seed | $revision"
  if [[ -n "${FORCE:-}" ]] || ! run_is_current "$out" "$key" command.txt; then
    rm -rf "$out"
    run "$QUADTUNE" tune --seed "$seed" --threads "$THREADS" --out "$out"
    echo "$key" > "$out/command.txt"
  fi
  run "$QUADTUNE" simulate --gains "$out/best_gains.ini" --json > "$out/nominal.json"
done
run "$QUADTUNE" simulate --gains published --json > "$scratch/published_nominal.json"
run "$PYTHON" "$STUDIES/plot/default_seeds.py" "$scratch" "$dir" 0 1 2 3 4 5
