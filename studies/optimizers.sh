#!/usr/bin/env bash
# Study 5: which optimiser to trust? Best cost against rollouts for CMA-ES, random search and
# each NLopt algorithm, over SEEDS seeds (1..SEEDS) at an equal budget of BUDGET rollouts, on the
# nominal plant alone (`tune --scenarios 1`: the CrazyS plant as the seed flew it, noise-free;
# all 14 gains with roll and pitch tied, started from the published set): the optimiser's
# landscape on one plant. (The default problem flies 8 plants per evaluation, so BUDGET = 1000
# would be 125 evaluations of it.) Each run's best gains are re-flown by a sweep, a check that
# the run's best is what the plant flies. Writes results/optimizers/: best_so_far.csv (every 10
# evaluations), final.csv (per run), final_reflown.csv (the sweep), convergence.png, final.png,
# summary.md, values.json. The runs themselves are in runs/studies/optimizers/budget<B>/ and are
# reused when complete (tune is deterministic).
#   BUDGET=1000 SEEDS=5: 60 runs, 60000 rollouts, about 18 minutes on 2 cores; BUDGET=600 for a
#   quicker look.
set -euo pipefail
source "$(dirname "$0")/common.sh"

BUDGET=${BUDGET:-1000}
SEEDS=${SEEDS:-5}
ALGORITHMS=${ALGORITHMS:-"cmaes random bobyqa cobyla sbplx neldermead praxis crs2 isres esch
                          direct-l mlsl"}
out=results/optimizers
scratch=$SCRATCH/optimizers/budget$BUDGET
mkdir -p "$out" "$scratch"
revision=$("$QUADTUNE" --version)
# The nominal plant alone; the study is about the search, so no held-out validation.
PROBLEM="--scenarios 1 --validation-plants 0"

# One tune per line "algo seed"; each on one thread, THREADS of them at a time (most NLopt
# algorithms evaluate one point at a time, so one thread per run wastes nothing).
jobs=()
for algo in $ALGORITHMS; do
  for seed in $(seq 1 "$SEEDS"); do
    dir=$scratch/$algo-$seed
    key="quadtune tune $PROBLEM --algo $algo --seed $seed --budget $BUDGET | $revision"
    run_is_current "$dir" "$key" tune_command.txt && continue
    jobs+=("$algo $seed")
  done
done
echo "optimizers: ${#jobs[@]} runs to do, budget $BUDGET" >&2
export scratch BUDGET revision PROBLEM
printf '%s\n' "${jobs[@]+"${jobs[@]}"}" | xargs -r -P "$THREADS" -L 1 bash -c '
  algo=$0 seed=$1 dir=$scratch/$0-$1
  rm -rf "$dir"
  "$QUADTUNE" tune $PROBLEM --algo "$algo" --seed "$seed" --budget "$BUDGET" --threads 1 \
    --out "$dir" > "$dir.log" 2>&1 ||
    { echo "optimizers: $algo seed $seed failed, see $dir.log" >&2; exit 255; }
  echo "quadtune tune $PROBLEM --algo $algo --seed $seed --budget $BUDGET | $revision" \
    > "$dir/tune_command.txt"
  echo "optimizers: $algo seed $seed done" >&2'

# Re-fly every run's best gains on the nominal plant.
sets=""
for algo in $ALGORITHMS; do
  for seed in $(seq 1 "$SEEDS"); do
    sets+="${sets:+,}$algo-$seed=$scratch/$algo-$seed/best_gains.ini"
  done
done
run "$QUADTUNE" sweep --overwrite --vary "gains=$sets" --threads "$THREADS" \
  --comment "regenerate: BUDGET=$BUDGET SEEDS=$SEEDS studies/optimizers.sh" \
  --out "$out/final_reflown.csv"
run "$PYTHON" "$STUDIES/plot/optimizers.py" "$out" "$scratch" "$BUDGET" "$SEEDS" $ALGORITHMS
