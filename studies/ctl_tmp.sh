#!/usr/bin/env bash
# Study: which law flies best, each tuned as well as it can be? The seed's law (eqs 10-13), the
# seed's own section VII sigmoid law, super-twisting on each surface and a smooth saturation
# (quadtune --controller), each given the default tune (CMA-ES, BUDGET rollouts over the eight
# training plants, validation on 16 held-out plants) with seeds 1..SEEDS, and one MOEA/D front
# per law (the front search study 8 ranks first; PARETO_BUDGET rollouts, seed 1, the default
# objectives). Each tune's best gains are re-flown on the nominal plant (`simulate --json`, for
# the figures a tune's summary does not hold: error per axis, heading, control effort), and so is
# the published set. Writes results/controllers/: summary.md (a row per tune and the mean per
# law: tracking, heading, saturation, chattering, commanded tilt, validation; a row per front),
# values.json, fronts.png (the fronts together, tracking against saturation) and
# <law>/best_gains.ini (the law's best tune by cost, loadable with
# `quadtune simulate --controller <law> --gains ...`). The runs are in
# runs/studies/controllers/ and are reused when complete (tune and pareto are deterministic).
#   BUDGET=16000 SEEDS=3 PARETO_BUDGET=16000: 12 tunes and 4 fronts, 256000 rollouts;
#   BUDGET=400 SEEDS=1 PARETO_BUDGET=200 EXTRA="--validation-plants 2" for a smoke test.
set -euo pipefail
source "$(dirname "$0")/common.sh"

BUDGET=${BUDGET:-16000}
SEEDS=${SEEDS:-3}
PARETO_BUDGET=${PARETO_BUDGET:-16000}
CONTROLLERS=${CONTROLLERS:-"seed sigmoid super-twisting smooth"}
EXTRA=${EXTRA:-}  # More options for every tune and front (e.g. a smaller --validation-plants).
out=results/controllers
scratch=$SCRATCH/controllers
mkdir -p "$out" "$scratch"
revision=$("$QUADTUNE" --version)

jobs=()
for law in $CONTROLLERS; do
  for seed in $(seq 1 "$SEEDS"); do
    key="quadtune tune --controller $law --seed $seed --budget $BUDGET $EXTRA | $revision"
    run_is_current "$scratch/tune-$law-$seed" "$key" command.txt || jobs+=("tune $law $seed")
  done
  key="quadtune pareto --controller $law --seed 1 --budget $PARETO_BUDGET $EXTRA | $revision"
  run_is_current "$scratch/pareto-$law" "$key" command.txt || jobs+=("pareto $law 1")
done
echo "controllers: ${#jobs[@]} runs to do (tune budget $BUDGET, front budget $PARETO_BUDGET)" >&2
export scratch BUDGET PARETO_BUDGET revision EXTRA
# One thread per run, THREADS runs at a time.
printf '%s\n' "${jobs[@]+"${jobs[@]}"}" | xargs -r -P "$THREADS" -L 1 bash -c '
  kind=$0 law=$1 seed=$2
  if [[ $kind == tune ]]; then
    dir=$scratch/tune-$law-$seed budget=$BUDGET label=tune extra=
  else
    dir=$scratch/pareto-$law budget=$PARETO_BUDGET label=pareto
    extra="--plot false"
  fi
  rm -rf "$dir"
  # shellcheck disable=SC2086
  "$QUADTUNE" "$kind" --controller "$law" --seed "$seed" --budget "$budget" --threads 1 $extra \
    $EXTRA --out "$dir" > "$dir.log" 2>&1 ||
    { echo "controllers: $kind $law seed $seed failed, see $dir.log" >&2; exit 255; }
  echo "quadtune $label --controller $law --seed $seed --budget $budget $EXTRA | $revision" \
    > "$dir/command.txt"
  echo "controllers: $kind $law seed $seed done" >&2'

# The re-flights on the nominal plant: one flight each, so not worth reusing.
"$QUADTUNE" simulate --gains published --json > "$scratch/published-nominal.json"
for law in $CONTROLLERS; do
  for seed in $(seq 1 "$SEEDS"); do
    dir=$scratch/tune-$law-$seed
    "$QUADTUNE" simulate --controller "$law" --gains "$dir/best_gains.ini" --json > "$dir/nominal.json"
  done
done
# shellcheck disable=SC2086
run "$PYTHON" "$STUDIES/plot/controllers.py" "$out" "$scratch" "$SEEDS" $CONTROLLERS
