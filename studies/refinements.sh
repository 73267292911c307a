#!/usr/bin/env bash
# The default tune's two refinements side by side, into results/refinements/: Sbplx (the
# default: one candidate a step) and CMA-ES with a small step (`--refine cmaes`: whole
# generations a step, which keep every worker busy), each on seeds 0..5 from the same CMA-ES
# search, each best set re-flown on the nominal plant (noise-free). The Sbplx tunes are those of
# studies/default_seeds.sh (run first when missing); the CMA-ES ones go to
# runs/studies/refinements/, skipped when current as there (FORCE=1 reruns them). summary.md is
# the table, values.json its means. 96000 rollouts (192000 when default_seeds has not run).
set -euo pipefail
source "$(dirname "$0")/common.sh"

revision=$("$QUADTUNE" --version)
seeds=(0 1 2 3 4 5)
dir=results/refinements scratch=$SCRATCH/refinements sbplx=$SCRATCH/default_seeds
mkdir -p "$dir" "$scratch"
for seed in "${seeds[@]}"; do
  if [[ ! -f $sbplx/seed_$seed/nominal.json ]]; then
    bash "$STUDIES/default_seeds.sh"
    break
  fi
done
for seed in "${seeds[@]}"; do
  out=$scratch/seed_$seed
  key="quadtune tune --seed $seed --refine cmaes | $revision"
  if [[ -n "${FORCE:-}" ]] || ! run_is_current "$out" "$key" command.txt; then
    rm -rf "$out"
    run "$QUADTUNE" tune --seed "$seed" --refine cmaes --threads "$THREADS" --out "$out"
    echo "$key" > "$out/command.txt"
  fi
  run "$QUADTUNE" simulate --gains "$out/best_gains.ini" --json > "$out/nominal.json"
done
run "$PYTHON" "$STUDIES/plot/refinements.py" "$sbplx" "$scratch" "$dir" "${seeds[@]}"
