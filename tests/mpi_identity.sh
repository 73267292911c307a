#!/usr/bin/env bash
# tune, sweep and pareto under mpirun against one process: every file byte for byte the same
# (summary.json but for wall_time_s and threads), and a tune interrupted under one rank count and
# resumed under another ends with the files of the uninterrupted run. Skipped (exit 77) where the
# binary was built without MPI or mpirun is missing.
# usage: tests/mpi_identity.sh QUADTUNE_BINARY MPI_BUILD(ON|OFF) MPIEXEC RANKS [mpirun options ...]
set -euo pipefail
binary=$1 ranks=$4
source "$(dirname "$0")/mpi_common.sh"
mpi_setup "mpi_identity ($ranks ranks)" "${@:2}"

# Every file of folder $1 is in folder $2 with the same bytes, and nothing else is there.
same_folder() {
  local a=$1 b=$2 name
  [[ "$(ls -A "$a")" == "$(ls -A "$b")" ]] ||
    fail "$b holds $(ls -A "$b" | tr '\n' ' ') where one process wrote $(ls -A "$a" | tr '\n' ' ')"
  for file in "$a"/*; do
    name=$(basename "$file")
    if [[ $name == summary.json ]]; then
      cmp -s <(comparable "$a/$name") <(comparable "$b/$name") || fail "$name differs"
    else
      cmp -s "$a/$name" "$b/$name" || fail "$name differs ($b)"
    fi
  done
}

# Three training plants: a batch of 16 candidates is 48 flights, split unevenly over the ranks.
# --plot false: report.html names its folder, so two folders' pages differ by that name.
tune=(tune --plant design --hold 2 --waypoints '0,0,0,0; 1,0,0,0.3' --seed 5 --scenarios 3
      --validation-plants 3 --budget 240 --plot false)
"$binary" "${tune[@]}" --threads 2 --out "$work/tune1" > /dev/null 2>&1
"${launcher[@]}" "$binary" "${tune[@]}" --threads 1 --out "$work/tuneN" > /dev/null 2> "$work/err" ||
  fail "tune failed: $(cat "$work/err")"
grep -q "$ranks MPI ranks flew" "$work/err" || fail "the batches were not spread: $(cat "$work/err")"
same_folder "$work/tune1" "$work/tuneN"

# Interrupted on this many ranks, resumed on one rank fewer (a single process for two).
status=0
"${launcher[@]}" "$binary" "${tune[@]}" --threads 1 --out "$work/resumed" \
  --checkpoint-seconds 0 --test-interrupt-after 40 > /dev/null 2> "$work/err" || status=$?
[[ $status -eq 130 ]] || fail "interrupted tune exited $status, not 130: $(cat "$work/err")"
grep -q '"status": "interrupted"' "$work/resumed/summary.json" || fail "no interrupted summary"
if ((ranks > 2)); then
  resume=("$mpiexec" -n $((ranks - 1)) "${launcher[@]:3}")
else
  resume=()
fi
"${resume[@]}" "$binary" tune --resume "$work/resumed" --plot false > /dev/null 2> "$work/err" ||
  fail "resume failed: $(cat "$work/err")"
same_folder "$work/tune1" "$work/resumed"

# A sweep of 6 points x 3 plants (18 flights).
sweep=(sweep --vary kd=1:3:3 --vary plant=design,crazys --scenarios 3 --hold 1
       --waypoints '0,0,0,0; 1,0,0,0.3')
mkdir "$work/sweep1" "$work/sweepN"
"$binary" "${sweep[@]}" --threads 2 --out "$work/sweep1/table.csv" > /dev/null 2>&1
"${launcher[@]}" "$binary" "${sweep[@]}" --threads 1 --out "$work/sweepN/table.csv" \
  > /dev/null 2> "$work/err" || fail "sweep failed: $(cat "$work/err")"
same_folder "$work/sweep1" "$work/sweepN"

# A front: 8 individuals, 3 generations, on two plants, and its validation.
pareto=(pareto --scenarios 2 --population 8 --generations 3 --validation-plants 2 --hold 1
        --waypoints '0,0,0,0; 3,0,0,1; 6,0.5,0.5,1' --plot=false)
"$binary" "${pareto[@]}" --threads 2 --out "$work/pareto1" > /dev/null 2>&1
"${launcher[@]}" "$binary" "${pareto[@]}" --threads 1 --out "$work/paretoN" \
  > /dev/null 2> "$work/err" || fail "pareto failed: $(cat "$work/err")"
same_folder "$work/pareto1" "$work/paretoN"
echo "mpi_identity: $ranks ranks wrote what one process writes (tune, resume, sweep, pareto)"
