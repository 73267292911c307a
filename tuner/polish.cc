#include "tuner/polish.h"

#include <algorithm>
#include <cmath>
#include <memory>
#include <stdexcept>

#include <ceres/ceres.h>

#include "sim/trace.h"

namespace quadtune {

namespace {

// Collects the position error every `stride` control steps into a fixed slice of residuals.
class ErrorSampler : public TraceSink {
 public:
  ErrorSampler(double* residuals, int samples, int stride, double scale, double fill)
      : residuals_(residuals), samples_(samples), stride_(stride), scale_(scale) {
    std::fill(residuals_, residuals_ + 3 * samples_, fill * scale_);
  }
  void record(const TraceRow& row) override {
    if (step_ % stride_ == 0 && sample_ < samples_) {
      const Eigen::Vector3d e = row.position_m - row.reference_position_m;
      for (int i = 0; i < 3; ++i) residuals_[3 * sample_ + i] = scale_ * e[i];
      ++sample_;
    }
    ++step_;
  }

 private:
  double* residuals_;
  int samples_, stride_;
  double scale_;
  long step_ = 0;
  int sample_ = 0;
};

class FlightResiduals : public ceres::CostFunction {
 public:
  FlightResiduals(Evaluator& evaluator, const SearchSpace& space, const PolishSettings& settings,
                  long first_index, const EvaluationRecorder& record)
      : evaluator_(evaluator),
        space_(space),
        settings_(settings),
        next_index_(first_index),
        record_(record) {
    const TuningProblem& p = evaluator.problem();
    const long control_steps =
        std::lround((p.trajectory.end_time() + p.options.hold_s) * p.options.control_rate_hz);
    samples_ =
        static_cast<int>((control_steps + settings.sample_stride - 1) / settings.sample_stride);
    scenarios_ = static_cast<int>(p.scenarios.size());
    per_flight_ = 3 * samples_ + 4;
    set_num_residuals(per_flight_ * scenarios_);
    mutable_parameter_block_sizes()->push_back(space.dimension());
  }

  long rollouts() const { return rollouts_; }
  long next_index() const { return next_index_; }
  long flights_per_jacobian() const { return (2L * space_.dimension() + 1) * scenarios_; }
  // A trial step and, if it is taken, the Jacobian at the new point.
  long flights_per_iteration() const { return flights_per_jacobian() + scenarios_; }
  const Evaluation& best() const { return best_; }
  const Eigen::VectorXd& best_point() const { return best_point_; }
  void seed_best(const Eigen::VectorXd& point, const Evaluation& e) {
    best_point_ = point;
    best_ = e;
  }

  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override {
    const int n = space_.dimension();
    const Eigen::Map<const Eigen::VectorXd> x(parameters[0], n);
    std::vector<Eigen::VectorXd> points{x};
    const bool want_jacobian = jacobians != nullptr && jacobians[0] != nullptr;
    std::vector<double> steps(n, 0.0);
    if (want_jacobian) {
      for (int i = 0; i < n; ++i) {
        // Central where the box allows, one-sided against a bound.
        const double up = std::min(x[i] + settings_.step, 1.0);
        const double down = std::max(x[i] - settings_.step, 0.0);
        Eigen::VectorXd plus = x, minus = x;
        plus[i] = up;
        minus[i] = down;
        points.push_back(plus);
        points.push_back(minus);
        steps[i] = up - down;
      }
    }
    const long flights = static_cast<long>(points.size()) * scenarios_;
    if (rollouts_ + flights > settings_.max_rollouts) return false;  // Out of budget.
    if (settings_.stop_requested && settings_.stop_requested()) return false;

    const int m = num_residuals();
    std::vector<double> all(static_cast<std::size_t>(m) * points.size());
    std::vector<Gains> gains;
    for (const auto& p : points) gains.push_back(space_.to_gains(p));
    const TuningProblem& problem = evaluator_.problem();
    const CostWeights& w = problem.weights;
    const double scale = std::sqrt(w.tracking / samples_) / w.tracking_scale_m;
    std::vector<std::unique_ptr<ErrorSampler>> samplers;
    std::vector<TraceSink*> sinks;
    for (std::size_t p = 0; p < points.size(); ++p) {
      for (int s = 0; s < scenarios_; ++s) {
        double* slice = all.data() + p * m + s * per_flight_;
        samplers.push_back(
            std::make_unique<ErrorSampler>(slice, samples_, settings_.sample_stride, scale,
                                           problem.options.limits.max_position_error_m));
        sinks.push_back(samplers.back().get());
      }
    }
    const std::vector<RolloutResult> results =
        evaluator_.fly_batch(gains, next_index_, sinks.data());
    rollouts_ += flights;

    for (std::size_t p = 0; p < points.size(); ++p) {
      for (int s = 0; s < scenarios_; ++s) {
        const CostTerms t = cost_terms(results[p * scenarios_ + s], w);
        double* tail = all.data() + p * m + s * per_flight_ + 3 * samples_;
        tail[0] = std::sqrt(t.heading);
        tail[1] = std::sqrt(t.saturation);
        tail[2] = std::sqrt(t.chattering);
        tail[3] = std::sqrt(t.failure);
      }
      const Evaluation e = evaluator_.combine(gains[p], &results[p * scenarios_]);
      record_(next_index_++, e);
      if (e.cost < best_.cost) {
        best_ = e;
        best_point_ = points[p];
      }
    }

    std::copy(all.begin(), all.begin() + m, residuals);
    if (want_jacobian) {
      Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>> jac(
          jacobians[0], m, n);
      for (int i = 0; i < n; ++i) {
        const double* plus = all.data() + (1 + 2 * i) * m;
        const double* minus = all.data() + (2 + 2 * i) * m;
        for (int r = 0; r < m; ++r) {
          jac(r, i) = steps[i] > 0.0 ? (plus[r] - minus[r]) / steps[i] : 0.0;
        }
      }
    }
    return true;
  }

 private:
  Evaluator& evaluator_;
  const SearchSpace& space_;
  PolishSettings settings_;
  int samples_ = 0;
  int scenarios_ = 0;
  int per_flight_ = 0;
  // Ceres calls Evaluate() through a const interface; the bookkeeping is this object's own.
  mutable long next_index_;
  mutable long rollouts_ = 0;
  mutable Evaluation best_;
  mutable Eigen::VectorXd best_point_;
  EvaluationRecorder record_;
};

// Stops Ceres before an iteration could need more flights than the budget has left, or once a
// stop is requested.
class BudgetCallback : public ceres::IterationCallback {
 public:
  BudgetCallback(const FlightResiduals& residuals, const PolishSettings& settings)
      : residuals_(residuals), settings_(settings) {}
  ceres::CallbackReturnType operator()(const ceres::IterationSummary&) override {
    const bool stop = settings_.stop_requested && settings_.stop_requested();
    return stop || residuals_.rollouts() + residuals_.flights_per_iteration() >
                       settings_.max_rollouts
               ? ceres::SOLVER_TERMINATE_SUCCESSFULLY
               : ceres::SOLVER_CONTINUE;
  }

 private:
  const FlightResiduals& residuals_;
  const PolishSettings& settings_;
};

}  // namespace

PolishResult polish(Evaluator& evaluator, const SearchSpace& space, const Eigen::VectorXd& start,
                    const Evaluation& start_evaluation, long first_index,
                    const PolishSettings& settings, const EvaluationRecorder& record) {
  if (!(settings.step > 0.0 && settings.step < 0.5) || settings.sample_stride < 1 ||
      settings.max_rollouts < 0) {
    throw std::invalid_argument("polish settings: need 0 < step < 0.5, stride >= 1, budget >= 0");
  }
  // Ceres owns the cost function; it must outlive the problem, so it is released to it.
  auto* residuals = new FlightResiduals(evaluator, space, settings, first_index, record);
  residuals->seed_best(start, start_evaluation);
  PolishResult result;
  result.best_point = start;
  result.best = start_evaluation;
  if (residuals->flights_per_jacobian() + 1 > settings.max_rollouts) {
    delete residuals;
    result.report = "skipped: the polish budget is smaller than one Jacobian";
    return result;
  }

  Eigen::VectorXd x = start;
  ceres::Problem problem;
  problem.AddResidualBlock(residuals, nullptr, x.data());
  for (int i = 0; i < space.dimension(); ++i) {
    problem.SetParameterLowerBound(x.data(), i, 0.0);
    problem.SetParameterUpperBound(x.data(), i, 1.0);
  }
  BudgetCallback budget(*residuals, settings);
  ceres::Solver::Options options;
  options.minimizer_type = ceres::TRUST_REGION;
  options.trust_region_strategy_type = ceres::LEVENBERG_MARQUARDT;
  options.linear_solver_type = ceres::DENSE_QR;
  options.max_num_iterations = 50;
  options.num_threads = 1;  // The flights inside an evaluation are already parallel.
  options.callbacks.push_back(&budget);
  options.logging_type = ceres::SILENT;
  ceres::Solver::Summary summary;
  ceres::Solve(options, &problem, &summary);

  result.rollouts = residuals->rollouts();
  result.iterations = static_cast<int>(summary.iterations.size());
  result.report = summary.BriefReport();
  result.improved = residuals->best().cost < start_evaluation.cost;
  if (result.improved) {
    result.best = residuals->best();
    result.best_point = residuals->best_point();
  }
  return result;
}

}  // namespace quadtune
