// Options for a scenario set (tuner/scenario_set.h): how many perturbed plants each point or
// candidate flies, how wide the perturbations are and how their costs combine. The names and
// defaults are tune's, so that `sweep --scenarios 8 --aggregate worst --seed S` flies the plants
// of `tune --scenarios 8 --aggregate worst --seed S` and prices them alike.
#pragma once

#include "cli/option_parsing.h"
#include "tuner/scenario_set.h"

namespace quadtune {

constexpr int kMaxScenarios = 10000;

struct ScenarioSetOptions {
  int count = 1;
  PerturbationRanges ranges;
  Aggregate aggregate = Aggregate::kMean;
  double cvar_alpha = 0.25;
};

// --scenarios (default `default_count`), --aggregate, --cvar-alpha, --perturb-*.
po::options_description scenario_set_options(int default_count = 1);
// Throws UsageError naming the option.
ScenarioSetOptions read_scenario_set_options(const po::variables_map& vm);

}  // namespace quadtune
