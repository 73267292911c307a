// Levenberg-Marquardt polish (Ceres) of a tuned point, on a residual vector.
//
// Residuals: the position error of every scenario's flight sampled every `sample_stride` control
// steps, scaled so that their sum of squares is w_track mean|e|^2 / tracking_scale^2, plus one
// residual sqrt(term) each for the heading, saturation, chattering and failure terms. So the least
// squares objective is J with its tracking term squared: near a good point the two agree on
// which way is down. Samples after a failure hold the failure's error limit, so the vector has a
// fixed length.
//
// The Jacobian is a central difference in the unit-box coordinates with a deliberately large
// step (default 0.01, i.e. 1 % of each gain's log range, about 6 % of the gain): the rotor clamp
// and the boundary layers make the simulated flight piecewise smooth, and a step of the 1e-6
// that suits smooth functions would measure the kinks, not the slope. The 2n + 1 flights of a
// Jacobian are flown as one parallel batch.
//
// Every flight is an evaluation: it is reported to `record` and counts toward `max_rollouts`.
// The polished point is kept only if its J is lower than the start's.
#pragma once

#include <functional>
#include <string>

#include <Eigen/Core>

#include "tuner/evaluator.h"
#include "tuner/search_space.h"

namespace quadtune {

struct PolishSettings {
  long max_rollouts = 600;
  double step = 0.01;       // Finite-difference step in unit-box coordinates.
  int sample_stride = 100;  // Control steps between tracking residuals.
  // Polled before each batch of flights; true ends the polish with the best point so far.
  std::function<bool()> stop_requested;
};

struct PolishResult {
  Eigen::VectorXd best_point;
  Evaluation best;
  bool improved = false;
  long rollouts = 0;
  int iterations = 0;
  std::string report;  // Ceres' brief report.
};

// `record(index, evaluation)` is called for every evaluation, in order, starting at
// `first_index`.
using EvaluationRecorder = std::function<void(long index, const Evaluation& evaluation)>;

PolishResult polish(Evaluator& evaluator, const SearchSpace& space, const Eigen::VectorXd& start,
                    const Evaluation& start_evaluation, long first_index,
                    const PolishSettings& settings, const EvaluationRecorder& record);

}  // namespace quadtune
