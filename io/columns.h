// One name per quantity, for every table and JSON object quadtune writes and reads: a flight's
// metrics (sim/metrics.h) under the names of docs/metrics.md, the cost's terms (tuner/cost.h)
// prefixed `cost_`, so that a term and the metric it prices never share a name (`chattering` is
// the metric in rad/s^2, `cost_chattering` its price in the cost), and in tables the gains
// prefixed `gain_` (inside a JSON `gains` object they are the gains file's keys). The writers
// and readers of sweep.csv, history.csv, all.csv and front.csv take their columns from here, in
// this order; tests/columns_test.cc checks that docs/metrics.md lists every name.
#pragma once

#include <span>
#include <string>
#include <string_view>

#include "sim/metrics.h"
#include "tuner/cost.h"

namespace quadtune {

struct MetricColumn {
  std::string_view name;
  std::string_view unit;  // SI, "1" for a fraction or a count.
  double& (*field)(Metrics&);
};

// Every metric, flown_time_s first: the order of every table's metric columns.
std::span<const MetricColumn> metric_columns();

struct CostTermColumn {
  std::string_view name;
  double CostTerms::*term;
};

// cost_tracking, cost_heading, cost_saturation, cost_chattering, cost_constraint, cost_failure:
// CostTerms' fields, in its order.
std::span<const CostTermColumn> cost_term_columns();

// The total cost, then the nominal plant's saturation above its budget
// (Evaluation::nominal_excess), which a table writes before and after the terms.
inline constexpr std::string_view kCostColumn = "cost";
inline constexpr std::string_view kNominalExcessColumn = "cost_nominal_saturation_excess";

// "gain_kp" for "kp": a gain's column in a table.
std::string gain_column(std::string_view gain);

}  // namespace quadtune
