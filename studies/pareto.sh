#!/usr/bin/env bash
# Study: which trade-off search to trust? The front's hypervolume against rollouts for pagmo2's
# NSGA-II, MOEA/D and NSPSO and the weighted-sum family of CMA-ES tunes (quadtune pareto --algo
# weighted-cmaes: 2 x objectives CMA-ES runs, one per weighting, an equal share each), at an equal
# budget of BUDGET rollouts, over SEEDS seeds (1..SEEDS), on the default scenario (the eight
# training plants, the default objectives tracking, heading, chattering, saturation, the
# hypervolume up to 10 scales per objective). Writes results/pareto/: hypervolume.csv (every
# generation of every run), final.csv (per run), hypervolume.png, front.png (the front of the run
# with the largest final hypervolume, with the published set and the knee) and summary.md. The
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
# The picture of the best run's front, drawn by the script pareto itself uses.
best=$(cat "$out/best_run.txt")
run "$PYTHON" scripts/plot_front.py "$scratch/$best"
cp "$scratch/$best/front.png" "$out/front.png"
