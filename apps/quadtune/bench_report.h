// The figures of `quadtune bench` and their two forms: a table for people and one JSON object
// (--json) for scripts, the same figures in both.
#pragma once

#include <ostream>
#include <string>
#include <vector>

#include "bench/controller_rollouts.h"
#include "bench/throughput.h"
#include "apps/quadtune/bench_python.h"

namespace quadtune {

// What a whole bench run measured beside its settings (BenchSettings).
struct BenchFigures {
  std::vector<ControllerRolloutTimes> laws;  // The laws of --controller.
  BenchReport report;                        // run_benchmarks' figures.
  double default_tune_s = 0.0;               // The default tune, scaled to its whole budget.
  double default_tune_fraction = 0.0;        // The share of its budget that was timed.
  PythonEvaluateTiming python;
};

// The laws' table (--controllers-only, and the last part of the whole table).
void print_controllers(std::ostream& out, const std::vector<ControllerRolloutTimes>& laws,
                       int repetitions);
// --controllers-only --json: the laws' figures, the batch width, `repetitions` and the revision.
std::string controllers_only_json(const std::vector<ControllerRolloutTimes>& laws, int repetitions);

// The whole run `s` timed, as the table and as one JSON object (without a final newline).
void print_bench_table(std::ostream& out, const BenchSettings& s, const BenchFigures& f);
std::string bench_json(const BenchSettings& s, const BenchFigures& f);

}  // namespace quadtune
