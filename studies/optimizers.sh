#!/usr/bin/env bash
# Study 5: which optimiser to trust? Best cost against rollouts for CMA-ES, random search and
# each NLopt algorithm, over SEEDS seeds (1..SEEDS) at an equal budget of BUDGET rollouts, on the
# default tuning problem (CrazyS plant, odometry noise, all 14 gains with roll and pitch tied,
# started from the published set). Each run's best gains are re-flown on one common scenario
# (seed 0), since a run's seed also draws its noise. Writes results/optimizers/:
# best_so_far.csv (every 10 evaluations), final.csv (per run), final_reflown.csv (the sweep),
# convergence.png, final.png, summary.md. The runs themselves are in
# runs/studies/optimizers/budget<B>/ and are reused when complete (tune is deterministic).
#   BUDGET=1000 SEEDS=5: 60 runs, 60000 rollouts, 18 minutes on 2 cores; BUDGET=600 for a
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

# One tune per line "algo seed"; each on one thread, THREADS of them at a time (most NLopt
# algorithms evaluate one point at a time, so one thread per run wastes nothing).
jobs=()
for algo in $ALGORITHMS; do
  for seed in $(seq 1 "$SEEDS"); do
    dir=$scratch/$algo-$seed
    key="quadtune tune --algo $algo --seed $seed --budget $BUDGET | $revision"
    run_is_current "$dir" "$key" tune_command.txt && continue
    jobs+=("$algo $seed")
  done
done
echo "optimizers: ${#jobs[@]} runs to do, budget $BUDGET" >&2
export scratch BUDGET revision
printf '%s\n' "${jobs[@]+"${jobs[@]}"}" | xargs -r -P "$THREADS" -L 1 bash -c '
  algo=$0 seed=$1 dir=$scratch/$0-$1
  rm -rf "$dir"
  "$QUADTUNE" tune --algo "$algo" --seed "$seed" --budget "$BUDGET" --threads 1 --out "$dir" \
    > "$dir.log" 2>&1 || { echo "optimizers: $algo seed $seed failed, see $dir.log" >&2; exit 255; }
  echo "quadtune tune --algo $algo --seed $seed --budget $BUDGET | $revision" > "$dir/tune_command.txt"
  echo "optimizers: $algo seed $seed done" >&2'

# Re-fly every run's best gains on the common scenario.
sets=""
for algo in $ALGORITHMS; do
  for seed in $(seq 1 "$SEEDS"); do
    sets+="${sets:+,}$algo-$seed=$scratch/$algo-$seed/best_gains.ini"
  done
done
run "$QUADTUNE" sweep --vary "gains=$sets" --seed 0 --threads "$THREADS" \
  --comment "regenerate: BUDGET=$BUDGET SEEDS=$SEEDS studies/optimizers.sh" \
  --out "$out/final_reflown.csv"
run "$PYTHON" "$STUDIES/plot/optimizers.py" "$out" "$scratch" "$BUDGET" "$SEEDS" $ALGORITHMS
