#!/usr/bin/env bash
# Signals and a dead rank under mpirun. SIGTERM to the job stops every rank after the batch in
# flight with every file complete (rank 0 exits 143 and says so; mpirun itself exits 1, as OpenMPI
# does whenever it was signalled); a rank killed mid-run fails the job with mpirun's message naming
# it, and leaves only complete files, from which --resume ends with the uninterrupted run's files.
# The rank is killed while rank 0 waits before its third batch (QUADTUNE_TEST_HOLD_BEFORE_BATCH,
# apps/quadtune/main.cc), so the run cannot finish first however loaded the machine.
# Skipped (exit 77) where the binary was built without MPI or mpirun is missing.
# usage: tests/mpi_signals.sh QUADTUNE_BINARY MPI_BUILD(ON|OFF) MPIEXEC
set -euo pipefail
binary=$1
source "$(dirname "$0")/mpi_common.sh"
mpi_setup mpi_signals "$2" "$3" 2
rows() { grep -vc -e '^#' "$1/history.csv" || true; }
# The pid of rank $2 of the mpirun $1.
rank_pid() {
  local p
  for p in $(pgrep -P "$1"); do
    if tr '\0' '\n' < "/proc/$p/environ" 2> /dev/null | grep -qx "OMPI_COMM_WORLD_RANK=$2"; then
      echo "$p"
      return
    fi
  done
}
# Starts a 2-rank tune of BUDGET ($2) rollouts into $work/$1 in the background (its mpirun's pid in
# `job`), and waits until it has written a checkpoint.
start_run() {
  "${launcher[@]}" "$binary" "${tune[@]}" --budget "$2" --out "$work/$1" --checkpoint-seconds 0 \
    > /dev/null 2> "$work/$1.err" &
  job=$!
  wait_for_rows "$work/$1"
}
# Waits (up to 30 s) until run folder $1 holds a checkpoint with at least one evaluation.
wait_for_rows() {
  for ((i = 0; i < 300; ++i)); do
    if [[ -f $1/summary.json ]] && (($(rows "$1") > 1)); then return; fi
    sleep 0.1
  done
  fail "no checkpoint in $1"
}

tune=(tune --plant design --hold 2 --waypoints '0,0,0,0; 1,0,0,0.3' --seed 9 --scenarios 3
      --validation-plants 2 --threads 1)
"$binary" "${tune[@]}" --budget 3000 --out "$work/reference" > /dev/null 2>&1

# SIGTERM to mpirun.
start_run term 1000000
kill -TERM "$job"
status=0
wait "$job" || status=$?
((status != 0)) || fail "mpirun exited 0 after SIGTERM"
grep -q "stopped by SIGTERM after" "$work/term.err" || fail "no stop message: $(cat "$work/term.err")"
grep -q '"status": "interrupted"' "$work/term/summary.json" || fail "summary not interrupted"
[[ "$(ls -A "$work/term" | tr '\n' ' ')" == "best_gains.ini config.ini history.csv scenario.ini summary.json " ]] ||
  fail "left in the folder: $(ls -A "$work/term" | tr '\n' ' ')"

# SIGTERM to rank 0 alone: mpirun passes its exit code on.
start_run rank0 1000000
kill -TERM "$(rank_pid "$job" 0)"
status=0
wait "$job" || status=$?
((status == 143)) || fail "exit $status after SIGTERM to rank 0, not 143: $(cat "$work/rank0.err")"

# Rank 1 killed: the job fails naming it; what is left resumes to the uninterrupted run.
QUADTUNE_TEST_HOLD_BEFORE_BATCH="3:$work/dead.go" \
  "${launcher[@]}" "$binary" "${tune[@]}" --budget 3000 --out "$work/dead" --checkpoint-seconds 0 \
  > /dev/null 2> "$work/dead.err" &
job=$!
for ((i = 0; i < 600; ++i)); do
  [[ -f $work/dead.go.held ]] && break
  sleep 0.05
done
[[ -f $work/dead.go.held ]] || fail "rank 0 never reached its third batch: $(cat "$work/dead.err")"
rank1=""
for ((i = 0; i < 100; ++i)); do
  rank1=$(rank_pid "$job" 1)
  [[ -n $rank1 ]] && break
  sleep 0.05
done
[[ -n $rank1 ]] || fail "no rank 1 among the children of mpirun $job"
kill -KILL "$rank1"
touch "$work/dead.go"
status=0
wait "$job" || status=$?
((status != 0)) || fail "mpirun exited 0 with a rank killed"
grep -q "rank 1 .*exited on signal 9" "$work/dead.err" || fail "no message names rank 1: $(cat "$work/dead.err")"
! grep -q '"status": "complete"' "$work/dead/summary.json" || fail "the run finished anyway"
"$binary" tune --resume "$work/dead" > /dev/null 2> "$work/resume.err" ||
  fail "resume after a dead rank failed: $(cat "$work/resume.err")"
grep -q "taking over the lock" "$work/resume.err" || fail "the killed run's lock was not taken over"
for file in history.csv best_gains.ini validation.csv validation.ini config.ini scenario.ini; do
  cmp -s "$work/reference/$file" "$work/dead/$file" || fail "$file differs after the resume"
done
cmp -s <(comparable "$work/reference/summary.json") <(comparable "$work/dead/summary.json") ||
  fail "summary.json differs after the resume"
echo "mpi_signals: SIGTERM stops the job with complete files; a dead rank fails it, and it resumes"
