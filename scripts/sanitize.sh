#!/usr/bin/env bash
# The sanitizer job: an AddressSanitizer + UndefinedBehaviorSanitizer build (build-asan/) that runs
# the fast unit tests and the command-line error tests, and a ThreadSanitizer build (build-tsan/)
# that runs the tests of the std::thread code: the refinement's lockstep runs, in tunes that are
# checkpointed, interrupted and resumed (OpenMP's regions fly on one thread there: below). Each
# builds only
# the targets it runs, without MPI and the Python module, so that it fits in a few minutes on 2
# cores; a finding fails the test that made it, with the sanitizer's report in ctest's output.
# usage: scripts/sanitize.sh [asan|tsan|all]   (default all; JOBS=N builds on N cores)
set -euo pipefail
if [[ "${1:-}" == "--help" || "${1:-}" == "-h" ]]; then sed -n '2,/^[^#]/s/^# \{0,1\}//p' "$0"; exit 0; fi
cd "$(dirname "$0")/.."
what=${1:-all}
jobs=${JOBS:-$(nproc)}
case $what in asan | tsan | all) ;; *)
  echo "sanitize: unknown job '$what': asan, tsan or all" >&2
  exit 2
  ;;
esac

# configure DIR FLAGS: a build at -O1 (the sanitizers' advice, and half the compile time of -O3;
# the same bits, as no level contracts or reorders floating point here) with the sanitizer's
# flags, frame pointers and line tables for its reports.
configure() {
  mkdir -p "$1"
  cmake -S . -B "$1" -DCMAKE_BUILD_TYPE=None -DQUADTUNE_MPI=OFF -DQUADTUNE_PYTHON=OFF \
    -DCMAKE_CXX_FLAGS="-O1 $2 -fno-omit-frame-pointer -g1" \
    -DCMAKE_EXE_LINKER_FLAGS="$2" -DCMAKE_SHARED_LINKER_FLAGS="$2" > "$1/configure.log"
}
# The tests of the targets built: every test that is not an unbuilt target's placeholder, a script
# of its own (MPI, Python, the install, the plots and the report, the documentation's examples, the
# subproject, the FMA scan, the scripts) or labelled slow.
not_built_or_scripts='_NOT_BUILT$|^(mpi|python|install|PlotTrace|Plots|Report|docs|cmake|NoFusedMultiplyAdd|scripts)\.'

if [[ $what == asan || $what == all ]]; then
  # Unit tests of every library and the command line's bad-input tests, which run the binary.
  asan_tests=(vehicle_test atomic_file_test mixer_test desaturation_test controller_structure_test
              trajectory_test trajectory_spec_test design_plant_test crazys_plant_test
              smc_controller_test controllers_test rollout_test metrics_test lane_math_test
              batch_rollout_test cost_test scenario_set_test search_space_test cmaes_test
              nlopt_optimizer_test random_search_test structure_options_test plant_file_test
              config_fuzz_test rollout_faults_test flight_runner_test cli_errors_test)
  # Not -fsanitize=bounds: GCC 12 instruments a subscript of a vector-extension type (a lane of
  # core/lanes.h) with a garbage index, and the code it builds then reads the wrong lane
  # (LaneMath.AnyAndAllOfEveryMask fails, and a 2-lane mask's loop reads far out of its array); an
  # access out of an object's bounds is ASan's to find.
  configure build-asan \
    "-fsanitize=address,undefined -fno-sanitize=bounds -fno-sanitize-recover=undefined"
  cmake --build build-asan -j"$jobs" --target quadtune "${asan_tests[@]}"
  # Leaks are checked too (ASan's default); a report ends the process with a failure.
  ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1 \
    ctest --test-dir build-asan -j"$jobs" -LE slow -E "$not_built_or_scripts" --output-on-failure
fi

if [[ $what == tsan || $what == all ]]; then
  # The std::thread code: the lockstep runs of the refinement, and the tunes around them that are
  # checkpointed, interrupted and resumed.
  tsan_tests=(lockstep_test batch_rollout_test flight_runner_test tune_test resume_test)
  # Of tune_test and resume_test, the runs on two threads and the refinement's two runs.
  tsan_selection='^(Lockstep|BatchRollout|FlyHere|LaneGroupWidth|BlockBounds)\.|^Tune\.(OneAndTwoThreads|PerCandidateStreams|TwoRefinementRuns)|^Resume\.(ResumingTwiceAndOnOtherThreadCounts|CmaesResumes)'
  configure build-tsan "-fsanitize=thread"
  cmake --build build-tsan -j"$jobs" --target quadtune "${tsan_tests[@]}"
  # GCC's libgomp is not built with TSan: its barriers are invisible to it, so every access after
  # an OpenMP region to what the region's threads wrote is reported as a race, wherever it is (no
  # suppression can tell those from real ones). So OMP_THREAD_LIMIT=1 flies every region on the
  # calling thread here; the regions' own thread safety is what the 1- and 2-thread bit-identity
  # tests check in the ordinary build.
  # (The test that counts a region's threads counts one here, so it is left to that build too.)
  OMP_THREAD_LIMIT=1 TSAN_OPTIONS="halt_on_error=1 second_deadlock_stack=1" \
    ctest --test-dir build-tsan -j"$jobs" -LE slow --output-on-failure -R "$tsan_selection" \
    -E "$not_built_or_scripts|^FlyHere\.ABatchOfOneGroupStartsNoThread\$"
fi
