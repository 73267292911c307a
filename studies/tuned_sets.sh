#!/usr/bin/env bash
# The tuned gain sets the studies compare with the published one, into results/tuned/:
#   default       quadtune tune: the default tune, the robust preset (presets/robust.ini: the
#                 flight stack's structure, CMA-ES over 12 training plants of a wide box flying
#                 trajectory families, survival-first validation; the default seed, 0)
#   nominal       quadtune tune --scenarios 1: the nominal plant alone, noise-free, as the seed
#                 flew it (the same 16000 rollouts on one plant): what over-fitting one plant gives
#   robust_worst  quadtune tune --aggregate worst: the default's training plants priced by the
#                 worst
#   handout       quadtune tune --preset handout: the earlier default (the seed's structure,
#                 eight plants on the handout flight alone), for comparison
# Each folder gets best_gains.ini, config.ini, scenario.ini (each under a line naming this
# script), summary.json (without the wall time and thread count, which vary from run to run;
# its `validation` holds the tune's held-out check) and tune_command.txt; the full tune folder,
# history and validation.csv included, is in runs/studies/tuned/. Then results/tuned/summary.md
# tabulates the sets. A tune is skipped when its folder holds the result of the same arguments
# from the same clean revision (tune is deterministic); FORCE=1 reruns it. 48000 rollouts; see
# timing.log in runs/studies for the time it took.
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

tune_set default
tune_set nominal --scenarios 1
tune_set robust_worst --aggregate worst
tune_set handout --preset handout
run "$PYTHON" "$STUDIES/plot/tuned_sets.py" results/tuned default nominal robust_worst handout
