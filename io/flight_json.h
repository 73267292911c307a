// The JSON object of one flight, as `quadtune simulate --json` prints it and Python's
// quadtune.fly returns it: the status and why a flight failed, the plant, the gains flown, each
// metric (sim/metrics.h), the constraints' limits and the cost with its terms.
#pragma once

#include <string>

#include "io/flight_options.h"
#include "sim/rollout.h"
#include "tuner/evaluator.h"

namespace quadtune {

// `result`, the flight `setup` describes, priced as `evaluation` (judge() of it alone).
std::string flight_json(const FlightSetup& setup, const RolloutResult& result,
                        const Evaluation& evaluation);

}  // namespace quadtune
