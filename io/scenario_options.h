// Options for a scenario set (tuner/scenario_set.h): how many perturbed plants each point or
// candidate flies, how wide the perturbations are and how their costs combine. The names and
// defaults are tune's, so that `sweep --scenarios 8 --aggregate worst --seed S` flies the plants
// of `tune --scenarios 8 --aggregate worst --seed S` and prices them alike.
#pragma once

#include "io/option_parsing.h"
#include "tuner/scenario_set.h"

namespace quadtune {

constexpr int kMaxScenarios = 10000;

struct ScenarioSetOptions {
  int count = 1;
  PerturbationRanges ranges;
  Aggregate aggregate = Aggregate::kMean;
  double cvar_alpha = 0.25;
  // What a validation stream flies after its `count` scenarios (the families are ranges'):
  // --validation-trajectories, --validation-wide-plants, --wide-scale.
  HeldOutGroups held_out;

  // Every scenario of a set drawn from `stream`: the held-out groups belong to validation.
  int total(ScenarioStream stream) const {
    return count + (stream == ScenarioStream::kValidation ? held_out.size() : 0);
  }
  ScenarioSet make(const Scenario& base, std::uint64_t seed, ScenarioStream stream) const;
};

// The wide box of the held-out wide plants: `ranges` with each half-width, the largest wind,
// gust and control delay and the sensor noise `scale` times as large (half-widths at most 0.9).
PerturbationRanges widened(const PerturbationRanges& ranges, double scale);

// --scenarios (default `default_count`), --aggregate, --cvar-alpha, --perturb-*,
// --trajectory-families, --validation-trajectories, --validation-wide-plants, --wide-scale.
po::options_description scenario_set_options(int default_count = 1);
// Throws UsageError naming the option.
ScenarioSetOptions read_scenario_set_options(const po::variables_map& vm);

}  // namespace quadtune
