# Sourced by every study script: where things are, the binary, Python, and small helpers.
#
#   QUADTUNE  the binary (default build/quadtune, as scripts/setup.sh builds it; used as it is)
#   BUILD=1   configure build/ if it is missing and bring it up to date (cmake --build build)
#             before the study, when QUADTUNE is not set
#   PYTHON    an interpreter with Debian's matplotlib and numpy (default /usr/bin/python3;
#             scripts/setup.sh installs them)
#   THREADS   threads for the rollouts (default: all cores; the results do not depend on it)
# Raw outputs that are not results (traces, tune folders, logs with wall times) go to
# runs/studies/, which git ignores. --help prints the study's header and these variables, and
# runs nothing.
set -euo pipefail

if [[ "${1:-}" == "--help" || "${1:-}" == "-h" ]]; then
  sed -n '2,/^[^#]/s/^# \{0,1\}//p' "$0"
  echo
  sed -n '/^#   QUADTUNE/,/^#   THREADS/s/^# \{0,1\}//p' "${BASH_SOURCE[0]}"
  exit 0
fi

STUDIES=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
REPO=$(cd "$STUDIES/.." && pwd)
cd "$REPO"
PYTHON=${PYTHON:-/usr/bin/python3}
THREADS=${THREADS:-$(nproc)}
SCRATCH=runs/studies
mkdir -p "$SCRATCH"

if [[ -z "${QUADTUNE:-}" ]]; then
  QUADTUNE=build/quadtune
  if [[ "${BUILD:-}" == 1 ]]; then
    if [[ ! -x $QUADTUNE ]]; then
      cmake -S . -B build -DCMAKE_BUILD_TYPE=Release >&2
    fi
    cmake --build build -j"$(nproc)" >&2
  fi
fi
if [[ ! -x $QUADTUNE ]]; then
  echo "$(basename "$0"): no $QUADTUNE; build it (scripts/setup.sh), set QUADTUNE, or run with" \
    "BUILD=1" >&2
  exit 1
fi
# A binary of another revision stamps that revision into the results: say so, do not rebuild.
binary_revision=$("$QUADTUNE" --version | sed -n 's/.*(\([0-9a-f]*\).*/\1/p')
tree_revision=$(git -C "$REPO" rev-parse --short=12 HEAD 2>/dev/null || true)
if [[ -n $tree_revision && $binary_revision != "$tree_revision" ]]; then
  echo "$(basename "$0"): note: $QUADTUNE is of revision $binary_revision, the tree is at" \
    "$tree_revision (BUILD=1 rebuilds it)" >&2
fi
export QUADTUNE PYTHON THREADS

if ! "$PYTHON" -c 'import matplotlib, numpy' 2>/dev/null; then
  echo "$(basename "$0"): $PYTHON lacks matplotlib or numpy; run scripts/setup.sh" >&2
  exit 1
fi

# For every sweep: a header line saying which script writes the file.
REGENERATE=(--comment "regenerate: studies/$(basename "$0")")
# sweep_sets FILE GAINS_AXIS ARGS...: a sweep of the gain sets GAINS_AXIS (gains=...) over the
# axes and options ARGS into FILE, replacing it, marked with how to regenerate it.
sweep_sets() {
  local file=$1 sets=$2
  shift 2
  run "$QUADTUNE" sweep --overwrite --vary "$sets" "$@" --threads "$THREADS" "${REGENERATE[@]}" \
    --out "$file"
}

# Prints a command, then runs it.
run() {
  echo "+ $*" >&2
  "$@"
}

# Whether the run in folder $1 is complete and was made by the command and revision $2, as its
# file $3 records (so it can be reused; a dirty revision never is).
run_is_current() {
  [[ -f $1/summary.json && -f $1/$3 && "$2" != *-dirty* && "$(cat "$1/$3")" == "$2" ]] &&
    grep -Eq '"complete": true|"status": "complete"' "$1/summary.json"
}

# The tuned gain sets several studies compare with the published one (studies/tuned_sets.sh).
DEFAULT_GAINS=results/tuned/default/best_gains.ini
NOMINAL_GAINS=results/tuned/nominal/best_gains.ini
ROBUST_WORST_GAINS=results/tuned/robust_worst/best_gains.ini
HANDOUT_GAINS=results/tuned/handout/best_gains.ini
ensure_tuned_sets() {
  if [[ ! -f $DEFAULT_GAINS || ! -f $NOMINAL_GAINS || ! -f $ROBUST_WORST_GAINS ||
        ! -f $HANDOUT_GAINS ]]; then
    bash "$STUDIES/tuned_sets.sh"
  fi
}
# The gains axis: the published set and the four tunes, labelled.
COMPARED_SETS="gains=published,default_tune=$DEFAULT_GAINS,nominal_tune=$NOMINAL_GAINS"
COMPARED_SETS+=",robust_worst=$ROBUST_WORST_GAINS,handout_tune=$HANDOUT_GAINS"
# A Crazyflie's sensor noise (the default tune's noisy plants), for the flights that need it:
# the nominal plant, like CrazyS's odometry, is noise-free by default.
SENSOR_NOISE=(--noise-position 5e-4 --noise-velocity 5e-3 --noise-attitude 1e-3 --noise-rate 5e-3)

# Appends "<script>: <seconds> s" to runs/studies/timing.log when the script ends.
STUDY_START=$SECONDS
log_time() {
  echo "$(date -u +%FT%TZ) $(basename "$0") $((SECONDS - STUDY_START)) s (threads $THREADS)" \
    >> "$SCRATCH/timing.log"
}
trap 'log_time' EXIT
