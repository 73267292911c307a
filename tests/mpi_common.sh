# What the MPI test scripts share (sourced): skips (exit 77) without an MPI build or mpirun, the
# launcher with what OpenMPI needs here (root is refused without --allow-run-as-root, and a
# container's shared-memory transport cannot map the other rank's memory: single-copy off), a
# scratch folder, fail() and the comparable part of a summary.
# usage: mpi_setup NAME MPI_BUILD(ON|OFF) MPIEXEC RANKS [mpirun options ...]
mpi_setup() {
  test_name=$1
  local built=$2
  mpiexec=$3
  if [[ $built != ON || ! -x $mpiexec ]]; then
    echo "$test_name: skipped: quadtune was built without MPI (QUADTUNE_MPI, libopenmpi-dev)"
    exit 77
  fi
  launcher=("$mpiexec" -n "$4" "${@:5}")
  if [[ $(id -u) -eq 0 ]]; then launcher+=(--allow-run-as-root); fi
  export OMPI_MCA_btl_vader_single_copy_mechanism=none
  work=$(mktemp -d)
  trap 'rm -rf "$work"' EXIT
}
fail() {
  echo "$test_name: $*" >&2
  exit 1
}
comparable() { grep -v -e '"wall_time_s"' -e '"threads"' "$1"; }
