#include "tuner/polish.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <stdexcept>
#include <tuple>

#include <ceres/ceres.h>
#include <fmt/format.h>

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
    if (!p.scenario_trajectories.empty()) {
      throw std::invalid_argument(
          "the polish samples the position error along one trajectory: it needs every scenario "
          "on the same one (no trajectory families)");
    }
    const long control_steps =
        std::lround((p.trajectory.end_time() + p.options.hold_s) * p.options.control_rate_hz);
    samples_ =
        static_cast<int>((control_steps + settings.sample_stride - 1) / settings.sample_stride);
    scenarios_ = static_cast<int>(p.scenarios.size());
    // The sampled position errors stand for the tracking term, the first capped term; every
    // other capped term and the failure term add one residual each.
    per_flight_ = 3 * samples_ + kOtherTerms;
    set_num_residuals(per_flight_ * scenarios_);
    mutable_parameter_block_sizes()->push_back(space.dimension());
  }

  long rollouts() const { return rollouts_; }
  long next_index() const { return next_index_; }
  long flights_per_jacobian() const { return (2L * space_.dimension() + 1) * scenarios_; }
  // The most one iteration flies: a candidate and, if it is accepted, the 2n differences at it
  // (its own residuals are kept from pricing it).
  long flights_per_iteration() const { return flights_per_jacobian(); }
  const Evaluation& best() const { return best_; }
  const Eigen::VectorXd& best_point() const { return best_point_; }
  void seed_best(const Eigen::VectorXd& point, const Evaluation& e) {
    best_point_ = point;
    best_ = e;
    start_tracking_ = e.terms.tracking;
  }

  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override {
    const int n = space_.dimension();
    const int m = num_residuals();
    const Eigen::Map<const Eigen::VectorXd> x(parameters[0], n);
    const bool want_jacobian = jacobians != nullptr && jacobians[0] != nullptr;
    // Ceres prices a candidate, then asks for the Jacobian at it once it accepts the step: the
    // candidate's residuals need not be flown again.
    const bool known = last_point_.size() == n && last_point_ == x;
    std::vector<Eigen::VectorXd> points;
    if (!known) points.push_back(x);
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
    std::vector<double> all(static_cast<std::size_t>(m) * points.size());
    if (!points.empty()) {
      const long flights = static_cast<long>(points.size()) * scenarios_;
      if (rollouts_ + flights > settings_.max_rollouts) return false;  // Out of budget.
      if (settings_.stop_requested && settings_.stop_requested()) return false;
      fly(points, all.data());
      if (settings_.on_progress) settings_.on_progress(next_index_, best_);
    }
    if (!known) {
      last_point_ = x;
      last_residuals_.assign(all.begin(), all.begin() + m);
    }
    std::copy(last_residuals_.begin(), last_residuals_.end(), residuals);
    if (want_jacobian) {
      Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>> jac(
          jacobians[0], m, n);
      const double* differences = all.data() + (known ? 0 : m);
      for (int i = 0; i < n; ++i) {
        const double* plus = differences + (2 * i) * m;
        const double* minus = differences + (2 * i + 1) * m;
        for (int r = 0; r < m; ++r) {
          jac(r, i) = steps[i] > 0.0 ? (plus[r] - minus[r]) / steps[i] : 0.0;
        }
      }
    }
    return true;
  }

 private:
  // Heading, saturation, chattering (the capped terms after tracking) and failure.
  static constexpr int kOtherTerms =
      static_cast<int>(std::tuple_size_v<decltype(CostTerms{}.capped_terms())>);

  // Flies `points` on every scenario, writes their residuals (m each, in order) to `out` and
  // records their evaluations.
  void fly(const std::vector<Eigen::VectorXd>& points, double* out) const {
    const int m = num_residuals();
    std::vector<Gains> gains;
    for (const auto& p : points) gains.push_back(space_.to_gains(p));
    const TuningProblem& problem = evaluator_.problem();
    const CostWeights& w = problem.weights;
    // Squares summing to w mean|e|^2 / scale^2 = T^2 / w, times w / (2 T0): the least-squares
    // objective then has J's slope in the tracking term T at the start's T0 (polish.h).
    double scale = std::sqrt(w.tracking / samples_) / w.tracking_scale_m;
    if (start_tracking_ > 0.0) scale *= std::sqrt(w.tracking / (2.0 * start_tracking_));
    std::vector<std::unique_ptr<ErrorSampler>> samplers;
    std::vector<TraceSink*> sinks;
    for (std::size_t p = 0; p < points.size(); ++p) {
      for (int s = 0; s < scenarios_; ++s) {
        double* slice = out + p * m + s * per_flight_;
        samplers.push_back(
            std::make_unique<ErrorSampler>(slice, samples_, settings_.sample_stride, scale,
                                           problem.options.limits.max_position_error_m));
        sinks.push_back(samplers.back().get());
      }
    }
    const std::vector<RolloutResult> results =
        evaluator_.fly_batch(gains, next_index_, sinks.data());
    rollouts_ += static_cast<long>(results.size());

    for (std::size_t p = 0; p < points.size(); ++p) {
      for (int s = 0; s < scenarios_; ++s) {
        const CostTerms t = cost_terms(results[p * scenarios_ + s], w);
        double* tail = out + p * m + s * per_flight_ + 3 * samples_;
        const auto capped = t.capped_terms();
        for (std::size_t k = 1; k < capped.size(); ++k) *tail++ = std::sqrt(capped[k]);
        *tail = std::sqrt(t.failure);
      }
      const Evaluation e = evaluator_.combine(gains[p], &results[p * scenarios_]);
      record_(next_index_++, e);
      if (e.cost < best_.cost) {
        best_ = e;
        best_point_ = points[p];
      }
    }
  }

  Evaluator& evaluator_;
  const SearchSpace& space_;
  PolishSettings settings_;
  int samples_ = 0;
  int scenarios_ = 0;
  int per_flight_ = 0;
  // Ceres calls Evaluate() through a const interface; the bookkeeping is this object's own.
  double start_tracking_ = 0.0;  // T0, the start's tracking term.
  mutable long next_index_;
  mutable long rollouts_ = 0;
  mutable Evaluation best_;
  mutable Eigen::VectorXd best_point_;
  mutable Eigen::VectorXd last_point_;          // The last point flown without its differences...
  mutable std::vector<double> last_residuals_;  // ... and its residuals.
  EvaluationRecorder record_;
};

// Stops Ceres before an iteration could need more flights than the budget has left, or once a
// stop is requested.
class BudgetCallback : public ceres::IterationCallback {
 public:
  BudgetCallback(const FlightResiduals& residuals, const PolishSettings& settings)
      : residuals_(residuals), settings_(settings) {}
  ceres::CallbackReturnType operator()(const ceres::IterationSummary&) override {
    stopped_on_request_ = settings_.stop_requested && settings_.stop_requested();
    return stopped_on_request_ || residuals_.rollouts() + residuals_.flights_per_iteration() >
                                      settings_.max_rollouts
               ? ceres::SOLVER_TERMINATE_SUCCESSFULLY
               : ceres::SOLVER_CONTINUE;
  }
  bool stopped_on_request() const { return stopped_on_request_; }

 private:
  bool stopped_on_request_ = false;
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
  result.cost_before = result.cost_after = start_evaluation.cost;
  // Iteration 0 flies the Jacobian at the start, and a step needs one iteration more.
  const long needed = residuals->flights_per_jacobian() + residuals->flights_per_iteration();
  if (needed > settings.max_rollouts) {
    delete residuals;
    result.message = fmt::format(
        "the polish budget of {} rollouts is less than a Jacobian and one step ({} rollouts)",
        settings.max_rollouts, needed);
    result.report = "skipped: " + result.message;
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
  // The budget ends the polish, not an iteration count: every iteration flies at least one
  // candidate, so this many is never reached.
  options.max_num_iterations = static_cast<int>(std::min<long>(
      settings.max_rollouts / static_cast<long>(evaluator.problem().scenarios.size()) + 1,
      std::numeric_limits<int>::max()));
  // No projected line search: its trials would each cost a Jacobian (see polish.h).
  options.max_num_line_search_step_size_iterations = 0;
  options.num_threads = 1;  // The flights inside an evaluation are already parallel.
  options.callbacks.push_back(&budget);
  options.logging_type = ceres::SILENT;
  ceres::Solver::Summary summary;
  ceres::Solve(options, &problem, &summary);

  result.ran = true;
  result.rollouts = residuals->rollouts();
  result.successful_steps = std::max(summary.num_successful_steps - 1, 0);  // Less iteration 0.
  result.iterations = result.successful_steps + summary.num_unsuccessful_steps;
  result.termination = ceres::TerminationTypeToString(summary.termination_type);
  result.message = summary.message;
  result.stopped_on_request =
      summary.termination_type == ceres::USER_SUCCESS && budget.stopped_on_request();
  result.ceres_initial_cost = summary.initial_cost;
  result.ceres_final_cost = summary.final_cost;
  result.report = summary.BriefReport();
  result.improved = residuals->best().cost < start_evaluation.cost;
  if (result.improved) {
    result.best = residuals->best();
    result.best_point = residuals->best_point();
  }
  result.cost_after = result.best.cost;
  return result;
}

std::string polish_summary_line(const PolishResult& r) {
  if (!r.ran) return fmt::format("polish: skipped, {}", r.message);
  // USER_SUCCESS is our callback's stop, whose message ("User callback returned ...") says
  // nothing a reader needs; the other terminations keep Ceres' message, which names the test.
  std::string why;
  if (r.termination == "USER_SUCCESS") {
    why = r.stopped_on_request
              ? "stopped on request"
              : "stopped by its budget: one more step would fly more rollouts than it has left";
  } else if (r.termination == "CONVERGENCE") {
    why = fmt::format("converged ({})", r.message);
  } else if (r.termination == "NO_CONVERGENCE") {
    why = fmt::format("stopped at its iteration limit ({})", r.message);
  } else {
    why = fmt::format("failed ({})", r.message);
  }
  return fmt::format(
      "polish: Ceres Levenberg-Marquardt, {} iterations ({} accepted), {}; cost {:.5g} -> "
      "{:.5g}{}, {} rollouts",
      r.iterations, r.successful_steps, why, r.cost_before, r.cost_after,
      r.improved ? "" : " (no better point: the search's best is kept)", r.rollouts);
}

}  // namespace quadtune
