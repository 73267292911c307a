#!/usr/bin/env bash
# Regenerates everything under results/: the tuned sets, then every study, then
# results/README.md. `studies/run_all.sh --fresh` deletes results/ and runs/studies/ first, so
# nothing is reused (the tunes and the optimiser runs are otherwise skipped when they are up to
# date for this revision). About 20 minutes on 2 cores from scratch (the tunes 5 minutes,
# studies/optimizers.sh 18), under a minute when the tunes and optimiser runs are reused.
# Building first (when QUADTUNE is not set) keeps the revision stamped into the CSVs that of the
# tree before any result is rewritten.
set -euo pipefail
source "$(dirname "$0")/common.sh"

if [[ "${1:-}" == "--fresh" ]]; then
  rm -rf results runs/studies
  mkdir -p "$SCRATCH"
fi
for study in tuned_sets published_vs_tuned seed_figures boundary_layer robustness control_rate \
             optimizers; do
  echo "=== $study" >&2
  bash "$STUDIES/$study.sh"
done
run "$PYTHON" "$STUDIES/plot/make_readme.py" "$STUDIES/results_readme.md" results/README.md
