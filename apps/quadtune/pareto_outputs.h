// The tables of a pareto run, each a row per evaluated candidate:
//   all.csv    every evaluation, in index order (written as it grows, like tune's history.csv)
//   front.csv  the non-dominated ones, with their validation on the held-out plants
// Columns: index, generation (0: the initial population), feasibility (feasible, violating,
// failed), fitness_<objective> for each objective (what the search minimised: the scaled
// objective, or the penalty), worst_ and cvar_rms_position_error_m (the robustness figures), then
// the columns of tune's history.csv (cost, its terms, every metric, failed and violating flights,
// the 14 gains), and in front.csv the validation figures. Numbers are in their shortest
// round-trip form, so a row read back is the evaluation bit for bit.
#pragma once

#include <string>
#include <vector>

#include "sweep/tune_validation.h"
#include "pareto/gain_search.h"

namespace quadtune {

std::string pareto_header_row(const std::vector<GainObjective>& objectives, bool front,
                              ControllerKind controller = ControllerKind::kSeed);
// `validation` only for a front row; null leaves its columns empty (an interrupted run).
std::string pareto_row(const ParetoRecord& record, const ValidationSummary* validation, bool front);

// all.csv read back (its comment lines and its rows); throws std::runtime_error naming the file and
// line for anything else.
struct ParetoLog {
  std::vector<std::string> comments;
  std::vector<ParetoRecord> rows;
};
ParetoLog read_pareto_log(const std::string& path, const std::vector<GainObjective>& objectives,
                          const CostWeights& weights, const Gains& start);

}  // namespace quadtune
