#!/usr/bin/env bash
# The tuned gain sets the studies compare with the published one, into results/tuned/:
#   nominal       quadtune tune (the default: CMA-ES, 8000 rollouts on the CrazyS plant with
#                 odometry noise, seed 0)
#   robust_worst  quadtune tune --scenarios 8 --aggregate worst --budget 16000: the worst of 8
#                 plants, the nominal one and 7 perturbed copies (tune's default ranges: mass and
#                 inertia +-20 %, kF and kM +-10 %, motor lag +-50 %, wind up to 0.05 m/s)
#   robust_mean   the same with --aggregate mean: the mean over the 8 plants
# Each folder gets best_gains.ini, config.ini, scenario.ini (each under a line naming this
# script), summary.json (without the wall time and thread count, which vary from run to run) and
# tune_command.txt; the full tune folder, history included, is in runs/studies/tuned/. Then
# results/tuned/summary.md tabulates the sets. A tune is skipped when its folder holds the result
# of the same arguments from the same clean revision (tune is deterministic); FORCE=1 reruns it.
# 40000 rollouts; see timing.log in runs/studies for the time it took.
set -euo pipefail
source "$(dirname "$0")/common.sh"

revision=$("$QUADTUNE" --version)

tune_set() {
  local name=$1
  shift
  local dir=results/tuned/$name scratch=$SCRATCH/tuned/$name
  local key="quadtune tune $* | $revision"
  if [[ -z "${FORCE:-}" && -f $dir/best_gains.ini && -f $dir/tune_command.txt &&
        "$(cat "$dir/tune_command.txt")" == "$key" && "$key" != *-dirty* ]]; then
    echo "tuned_sets: $name is up to date ($key)" >&2
    return
  fi
  rm -rf "$scratch"
  run "$QUADTUNE" tune "$@" --threads "$THREADS" --out "$scratch"
  mkdir -p "$dir"
  for file in best_gains.ini config.ini scenario.ini; do
    { echo "# copied from $scratch/$file; regenerate: studies/tuned_sets.sh"
      cat "$scratch/$file"; } > "$dir/$file"
  done
  "$PYTHON" "$STUDIES/plot/strip_summary.py" "$scratch/summary.json" "$scratch/" "$dir/" \
    > "$dir/summary.json"
  echo "$key" > "$dir/tune_command.txt"
}

tune_set nominal
tune_set robust_worst --scenarios 8 --aggregate worst --budget 16000
tune_set robust_mean --scenarios 8 --aggregate mean --budget 16000
run "$PYTHON" "$STUDIES/plot/tuned_sets.py" results/tuned nominal robust_worst robust_mean
