#!/usr/bin/env bash
# Regenerates everything under results/: the tuned sets, then every study, then
# results/README.md. `studies/run_all.sh --fresh` deletes results/ and runs/studies/ first, so
# nothing is reused (the tunes and the optimiser runs are otherwise skipped when they are up to
# date for this revision). See results/README.md ("Run times") for how long each part takes;
# runs/studies/timing.log has the times of the last runs. BUILD=1 brings build/ up to date first
# (when QUADTUNE is not set), so that the revision stamped into the CSVs is the tree's.
set -euo pipefail
source "$(dirname "$0")/common.sh"

if [[ "${1:-}" == "--fresh" ]]; then
  rm -rf results runs/studies
  mkdir -p "$SCRATCH"
fi
for study in tuned_sets default_seeds refinements published_vs_tuned seed_figures boundary_layer robustness control_rate \
             optimizers generalisation pareto controllers identification envelope battery; do
  echo "=== $study" >&2
  bash "$STUDIES/$study.sh"
done
run "$PYTHON" "$STUDIES/plot/make_readme.py" "$STUDIES/results_readme.md" results/README.md
