#!/usr/bin/env bash
# Study: which trade-off search to trust? The front's hypervolume against rollouts for pagmo2's
# NSGA-II, MOEA/D and NSPSO and the weighted-sum family of CMA-ES tunes (quadtune pareto --algo
# weighted-cmaes: 2 x objectives CMA-ES runs, one per weighting, an equal share each), at an equal
# budget of BUDGET rollouts, over SEEDS seeds (1..SEEDS), on the default scenario (the eight
# training plants, the default objectives tracking, heading, chattering, saturation, the
# hypervolume up to 10 scales per objective). Writes results/pareto/: hypervolume.csv (every
# generation of every run), final.csv (per run), hypervolume.png, summary.md, front.png (the
# front of the default scenario with every set marked), recommended.ini and recommended.md (the
# point to fly, validated on held-out plants, beside the default tune). The
# runs are in runs/studies/pareto/budget<B>/ and are reused when complete (pareto is
# deterministic).
#   BUDGET=16000 SEEDS=3: 12 runs, 192000 rollouts, 6.5 minutes on 2 cores; BUDGET=4000
#   SEEDS=2 for a quicker look (8 runs, 32000 rollouts).
set -euo pipefail
source "$(dirname "$0")/common.sh"

BUDGET=${BUDGET:-16000}
SEEDS=${SEEDS:-3}
ALGORITHMS=${ALGORITHMS:-"nsga2 moead nspso weighted-cmaes"}
EXTRA=${EXTRA:-}  # More pareto options for every run (e.g. "--scenarios 1" for a smoke test).
out=results/pareto
scratch=$SCRATCH/pareto/budget$BUDGET
mkdir -p "$out" "$scratch"
revision=$("$QUADTUNE" --version)

jobs=()
for algo in $ALGORITHMS; do
  for seed in $(seq 1 "$SEEDS"); do
    dir=$scratch/$algo-$seed
    key="quadtune pareto --algo $algo --seed $seed --budget $BUDGET $EXTRA | $revision"
    run_is_current "$dir" "$key" pareto_command.txt && continue
    jobs+=("$algo $seed")
  done
done
echo "pareto: ${#jobs[@]} runs to do, budget $BUDGET" >&2
export scratch BUDGET revision EXTRA
# One thread per run, THREADS runs at a time (MOEA/D asks for one candidate at a time).
printf '%s\n' "${jobs[@]+"${jobs[@]}"}" | xargs -r -P "$THREADS" -L 1 bash -c '
  algo=$0 seed=$1 dir=$scratch/$0-$1
  rm -rf "$dir"
  # shellcheck disable=SC2086
  "$QUADTUNE" pareto --algo "$algo" --seed "$seed" --budget "$BUDGET" --validation-plants 0 \
    --plot false --threads 1 $EXTRA --out "$dir" > "$dir.log" 2>&1 ||
    { echo "pareto: $algo seed $seed failed, see $dir.log" >&2; exit 255; }
  echo "quadtune pareto --algo $algo --seed $seed --budget $BUDGET $EXTRA | $revision" \
    > "$dir/pareto_command.txt"
  echo "pareto: $algo seed $seed done" >&2'

run "$PYTHON" "$STUDIES/plot/pareto.py" "$out" "$scratch" "$BUDGET" "$SEEDS" $ALGORITHMS

# The front a user picks from: the best algorithm's search again with every set of the project
# marked on it (the published set, the other public sets, the tuned sets of studies/tuned_sets.sh)
# and every front point validated on VALIDATION held-out plants; then the point to fly, picked
# by a rule (RECOMMEND: within the published set's saturation on the training plants and twice
# its chattering, the lowest RMS error) and re-flown on the held-out plants beside the default.
VALIDATION=${VALIDATION:-16}
RECOMMEND_ALGO=${RECOMMEND_ALGO:-moead}
ensure_tuned_sets
marks="default=$DEFAULT_GAINS,nominal=$NOMINAL_GAINS,robust_worst=$ROBUST_WORST_GAINS"
marks+=",public_95_6,public_100_5,public_90_10"
marked=$scratch/marked-$RECOMMEND_ALGO-1
key="quadtune pareto --algo $RECOMMEND_ALGO --seed 1 --budget $BUDGET --validation-plants $VALIDATION --mark $marks $EXTRA | $revision | $(cat "$DEFAULT_GAINS" "$NOMINAL_GAINS" "$ROBUST_WORST_GAINS" | cksum)"
if ! run_is_current "$marked" "$key" pareto_command.txt; then
  rm -rf "$marked"
  # shellcheck disable=SC2086
  run "$QUADTUNE" pareto --algo "$RECOMMEND_ALGO" --seed 1 --budget "$BUDGET" \
    --validation-plants "$VALIDATION" --mark "$marks" --threads "$THREADS" $EXTRA \
    --out "$marked" > "$marked.log"
  echo "$key" > "$marked/pareto_command.txt"
fi
cp "$marked/front.png" "$out/front.png"
# shellcheck disable=SC2046
run "$QUADTUNE" pareto --overwrite --pick "$marked" $("$PYTHON" "$STUDIES/plot/pareto_pick.py" bounds "$marked") \
  --prefer tracking --out "$out/recommended.ini"
cp "$marked/knee.ini" "$scratch/knee.ini"
# The recommended point, the knee, the default tune and the published set on plants neither the
# tunes nor the front's validation drew (seed 7 of the validation stream), and the nominal one.
run "$QUADTUNE" sweep --overwrite --vary "gains=published,default=$DEFAULT_GAINS,recommended=$out/recommended.ini,knee=$scratch/knee.ini" \
  --scenarios $((VALIDATION + 1)) --scenario-stream validation --seed 7 --per-scenario \
  --threads "$THREADS" --out "$out/recommended_flights.csv" \
  --comment "regenerate: studies/pareto.sh (the recommended point against the default, the knee and the published set)"
run "$PYTHON" "$STUDIES/plot/pareto_pick.py" report "$out" "$marked"
