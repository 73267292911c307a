// The report a tune ends with: beside the cost, what the gains do physically against the
// published set's (tracking per axis, saturation, chattering, commanded tilt) on the nominal
// plant, with sensor noise and on the training plants, and the held-out validation's verdict,
// so that a lower cost can never hide a worse flight.
#pragma once

#include <string>

#include "sweep/tune_validation.h"
#include "tuner/evaluator.h"

namespace quadtune {

// `validation` may be null (an interrupted run is not validated); `nominal` names the nominal
// plant and what it flies, e.g. "crazyflie flying circle:radius=1" (flight_description).
std::string tune_report(const Evaluation& best, const Evaluation& published, int training_scenarios,
                        const Validation* validation, const std::string& nominal);

// The summary.json object of an evaluation: cost, terms, failed and violating flights, and the
// mean metrics behind them.
std::string evaluation_json(const Evaluation& evaluation);

}  // namespace quadtune
