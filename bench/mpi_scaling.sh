#!/usr/bin/env bash
# The MPI benchmark: tune evaluations per second on 2 ranks x 1 thread against 1 process x 2
# threads on this machine, the bytes a batch sends, how evenly the static blocks load the ranks,
# and from those a model of the efficiency at 8, 64 and 512 ranks (README, Many processes).
# usage: bench/mpi_scaling.sh [QUADTUNE_BINARY] [PAIRS] [BUDGET]
#   PAIRS (3) adjacent runs of each layout, BUDGET (4000) rollouts of the default tune's design.
set -euo pipefail
if [[ "${1:-}" == "--help" || "${1:-}" == "-h" ]]; then sed -n '2,/^[^#]/s/^# \{0,1\}//p' "$0"; exit 0; fi
binary=${1:-build/quadtune} pairs=${2:-3} budget=${3:-4000}
launcher=(mpirun -n 2 ${MPI_OPTIONS:-})
if [[ $(id -u) -eq 0 ]]; then launcher+=(--allow-run-as-root); fi
export OMPI_MCA_btl_vader_single_copy_mechanism=none
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

number() { sed -n "s/^  \"$2\": \([0-9.e+-]*\).*/\1/p" "$1/summary.json" | head -1; }
tune=(tune --budget "$budget" --validation-plants 1)
one=() two=() stats=""
for ((i = 0; i < pairs; ++i)); do
  "$binary" "${tune[@]}" --threads 2 --out "$work/one" --overwrite > /dev/null 2>&1
  one+=("$(awk -v e="$(number "$work/one" evaluations)" -v t="$(number "$work/one" wall_time_s)" \
            'BEGIN { print e / t }')")
  "${launcher[@]}" "$binary" "${tune[@]}" --threads 1 --out "$work/two" --overwrite \
    > /dev/null 2> "$work/err"
  two+=("$(awk -v e="$(number "$work/two" evaluations)" -v t="$(number "$work/two" wall_time_s)" \
            'BEGIN { print e / t }')")
  stats=$(grep "MPI ranks flew" "$work/err")
done
cmp -s "$work/one/history.csv" "$work/two/history.csv" || {
  echo "mpi_scaling: the two layouts wrote different histories" >&2
  exit 1
}
median() { printf '%s\n' "$@" | sort -g | awk '{ v[NR] = $1 } END { print (v[int((NR + 1) / 2)] + v[int(NR / 2) + 1]) / 2 }'; }
m1=$(median "${one[@]}") m2=$(median "${two[@]}")
echo "tune evaluations/s, 1 process x 2 threads: ${one[*]} (median $m1)"
echo "tune evaluations/s, 2 ranks x 1 thread:    ${two[*]} (median $m2)"
awk -v a="$m2" -v b="$m1" 'BEGIN { printf "ratio 2 ranks / 2 threads: %.3f\n", a / b }'
echo "$stats"

# The model. A batch of the default tune is 16 candidates x 8 plants = 128 flights, 16 lane
# groups (eight lanes with AVX-512). On P ranks a batch takes
#   T(P) = t_batch / min(P, G) x imbalance + (P - 1) alpha + bytes / beta
# with t_batch one thread's time for the batch (from the 1-process rate), G the lane groups, the
# imbalance measured at 2 ranks, alpha the cost of a message (5 us), beta the link (5 GB/s);
# efficiency E = t_batch / (P T(P)). Rank 0's work between batches is left out (small here).
kb_out=$(sed -n 's/.* \([0-9.]*\) kB to the other ranks.*/\1/p' <<< "$stats")
kb_back=$(sed -n 's/.* and \([0-9.]*\) kB back.*/\1/p' <<< "$stats")
busiest=$(sed -n 's/.*flew \([0-9.]*\)x the mean.*/\1/p' <<< "$stats")
awk -v rate="$m1" -v out="$kb_out" -v back="$kb_back" -v imb="$busiest" 'BEGIN {
  flights = 128; groups = 16; alpha = 5e-6; beta = 5e9
  t_batch = 16 / rate * 2          # one thread flying the whole batch (s)
  per_flight = (out + back) * 1e3 / (flights / 2)   # bytes per flight, both ways
  for (k = 0; k < 4; ++k) {
    P = (k == 0) ? 8 : (k == 1) ? 64 : 512
    if (k == 3) { P = 512; flights = 128 * 64; groups = 16 * 64 }  # population 1024
    busy = (P < groups ? P : groups)
    t_ranks = t_batch * flights / 128 / busy * imb
    t_comm = (P - 1) * alpha + flights * per_flight / beta
    E = (t_batch * flights / 128) / (P * (t_ranks + t_comm))
    printf "model: %4d ranks, %5d flights per batch: %.2f ms per batch, efficiency %.0f %%\n",
           P, flights, 1e3 * (t_ranks + t_comm), 100 * E
  }
}'
