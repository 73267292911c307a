// Options for the cost's weights and scales, shared by simulate (which reports the cost of its
// flight) and tune (which minimises it).
#pragma once

#include "io/option_parsing.h"
#include "tuner/cost.h"

namespace quadtune {

po::options_description cost_options();
// Throws UsageError naming the option.
CostWeights read_cost_weights(const po::variables_map& vm);

}  // namespace quadtune
