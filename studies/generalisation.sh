#!/usr/bin/env bash
# Study 7: does a tune generalise to plants it never saw? The default tune trained on 1, 2, 4, 8
# and 16 plants (the nominal plant, the nominal plant with a Crazyflie's sensor noise, then
# perturbed plants within tune's default ranges), each with and without the commanded-tilt
# constraints, at the same number of candidates (so a tune on N plants flies N times the
# rollouts), each validated on 64 held-out plants drawn from the validation stream. Then a
# family of tunes along the tracking weight (the default's other settings, at the same number of
# candidates: tracking weight 8 is the default tune with a budget of 8 x CANDIDATES rollouts) for
# the trade of tracking against saturation and chattering on the nominal plant, with the
# published set and the default tune (results/tuned/default) marked.
# Writes results/generalisation/: training_plants.csv (a row per tune), family.csv,
# generalisation.png, tradeoff.png, summary.md, values.json. The tune folders (validation.csv
# with 2 x 66 flights each) stay in runs/studies/generalisation/.
set -euo pipefail
source "$(dirname "$0")/common.sh"
ensure_tuned_sets

out=results/generalisation
scratch=$SCRATCH/generalisation
mkdir -p "$out" "$scratch"
CANDIDATES=${CANDIDATES:-1500}   # Evaluations per tune; each flies every training plant.
UNCONSTRAINED=(--max-commanded-tilt 90 --max-commanded-tilt-peak 90)

tune_into() {
  local dir=$1
  shift
  if [[ -z "${FORCE:-}" && -f $dir/summary.json && -f $dir/command.txt &&
        "$(cat "$dir/command.txt")" == "$* | $("$QUADTUNE" --version)" ]]; then
    echo "generalisation: $dir is up to date" >&2
    return
  fi
  run "$QUADTUNE" tune "$@" --threads "$THREADS" --overwrite --out "$dir" > "$dir.log"
  echo "$* | $("$QUADTUNE" --version)" > "$dir/command.txt"
}

for plants in 1 2 4 8 16; do
  budget=$((plants * CANDIDATES))
  tune_into "$scratch/constrained_$plants" --scenarios "$plants" --budget "$budget" \
    --validation-plants 64
  tune_into "$scratch/unconstrained_$plants" --scenarios "$plants" --budget "$budget" \
    --validation-plants 64 "${UNCONSTRAINED[@]}"
done
for weight in 0.5 1 2 4 8 16 32; do
  tune_into "$scratch/family_$weight" --weight-tracking "$weight" --budget $((8 * CANDIDATES)) \
    --validation-plants 0
done
run "$PYTHON" "$STUDIES/plot/generalisation.py" "$scratch" "$out" "$CANDIDATES" \
  results/tuned/default/summary.json
