#!/usr/bin/env bash
# The default tune's refinements side by side, into results/refinements/: the default (two Sbplx
# runs side by side, the second with twice the step, whose pairs of candidates keep two workers
# busy), one Sbplx run (`--refine-runs 1`: one candidate a step) and CMA-ES with a small step
# (`--refine cmaes`: whole generations a step), each on seeds 0..5 from the same CMA-ES search,
# each best set re-flown on the nominal plant (noise-free). The default tunes are those of
# studies/default_seeds.sh (run first, which skips them when current); the others go to
# runs/studies/refinements/<name>/, skipped when current as there (FORCE=1 reruns them).
# summary.md is the table, values.json its means. 192000 rollouts (288000 when default_seeds'
# tunes are not current).
set -euo pipefail
source "$(dirname "$0")/common.sh"

revision=$("$QUADTUNE" --version)
seeds=(0 1 2 3 4 5)
dir=results/refinements scratch=$SCRATCH/refinements default=$SCRATCH/default_seeds
declare -A options=([one_run]="--refine-runs 1" [cmaes]="--refine cmaes")
mkdir -p "$dir" "$scratch"
# The default tunes, brought up to date (default_seeds.sh skips those current for this revision).
bash "$STUDIES/default_seeds.sh"
for name in one_run cmaes; do
  for seed in "${seeds[@]}"; do
    out=$scratch/$name/seed_$seed
    # shellcheck disable=SC2206  # The options are words.
    extra=(${options[$name]})
    key="quadtune tune --seed $seed ${options[$name]} | $revision"
    if [[ -n "${FORCE:-}" ]] || ! run_is_current "$out" "$key" command.txt; then
      rm -rf "$out"
      mkdir -p "$scratch/$name"
      run "$QUADTUNE" tune --seed "$seed" "${extra[@]}" --threads "$THREADS" --out "$out"
      echo "$key" > "$out/command.txt"
    fi
    run "$QUADTUNE" simulate --gains "$out/best_gains.ini" --json > "$out/nominal.json"
  done
done
run "$PYTHON" "$STUDIES/plot/refinements.py" "$default" "$scratch/one_run" "$scratch/cmaes" "$dir" \
  "${seeds[@]}"
