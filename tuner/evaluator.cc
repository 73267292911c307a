#include "tuner/evaluator.h"

#include <algorithm>
#include <cmath>
#include <exception>
#include <stdexcept>

#include <fmt/format.h>
#include <omp.h>

#include "core/random.h"
#include "core/value_checks.h"
#include "tuner/flight_runner.h"

namespace quadtune {

void validate(const TuningProblem& p) {
  if (p.scenarios.empty()) throw std::invalid_argument("a tuning problem needs a scenario");
  const std::size_t n = p.scenarios.size();
  if (!p.scenario_trajectories.empty() && p.scenario_trajectories.size() != n) {
    throw std::invalid_argument(fmt::format("a tuning problem of {} scenarios has {} trajectories",
                                            n, p.scenario_trajectories.size()));
  }
  if (!p.tracking_scales_m.empty() && p.tracking_scales_m.size() != n) {
    throw std::invalid_argument(fmt::format(
        "a tuning problem of {} scenarios has {} tracking scales", n, p.tracking_scales_m.size()));
  }
  for (const double scale : p.tracking_scales_m) require_positive(scale, "tracking scale");
}

Evaluator::Evaluator(const TuningProblem& problem, int threads)
    : problem_(problem), threads_(threads) {
  if (threads < 1) throw std::invalid_argument("threads must be >= 1");
  validate(problem);
}

Scenario Evaluator::scenario_for(int scenario, long candidate_index) const {
  Scenario s = problem_.scenarios[scenario];
  if (problem_.streams == NoiseStreams::kPerCandidate) {
    s.seed = derive_seed({s.seed, static_cast<std::uint64_t>(candidate_index)});
  }
  return s;
}

std::vector<RolloutResult> Evaluator::fly_batch(const std::vector<Gains>& candidates,
                                                long first_index, TraceSink* const* traces) {
  const int n_scenarios = static_cast<int>(problem_.scenarios.size());
  const long n_flights = static_cast<long>(candidates.size()) * n_scenarios;
  std::vector<RolloutResult> results(n_flights);
  std::vector<std::exception_ptr> errors(n_flights);

  // Flights are independent. Untraced flights go in lanes of kBatchWidth, flown together
  // (bit-identical to flying them one by one): scenario by scenario, the candidates side by
  // side, so that with common random numbers a batch's lanes share one noise and gust seed,
  // drawn once for all of them (LaneNormals). fly_rollouts flies them here or spreads them over
  // an MPI job's ranks (tuner/flight_runner.h); every flight's result lands in its own slot.
  std::vector<Scenario> scenarios(n_flights);
  std::vector<RolloutInputs> inputs;
  inputs.reserve(n_flights);
  for (long j = 0; j < n_flights; ++j) {
    scenarios[j] = scenario_for(static_cast<int>(j % n_scenarios), first_index + j / n_scenarios);
    inputs.push_back({problem_.model, candidates[j / n_scenarios],
                      problem_.trajectory_of(static_cast<std::size_t>(j % n_scenarios)),
                      scenarios[j], problem_.options, problem_.crazys, problem_.plant_vehicle});
  }
  std::vector<long> order;  // Flight indices, scenario-major.
  order.reserve(n_flights);
  for (long s = 0; s < n_scenarios; ++s) {
    for (long j = s; j < n_flights; j += n_scenarios) order.push_back(j);
  }
  std::vector<const RolloutInputs*> pointers(n_flights);
  for (long k = 0; k < n_flights; ++k) pointers[k] = &inputs[order[k]];
  if (traces != nullptr) {
    // Traced flights stay in this process, where their sinks are, one by one, on no more
    // threads than flights (fly_here's rule).
    const int team = static_cast<int>(std::min<long>(threads_, n_flights));
#pragma omp parallel for schedule(dynamic, 1) num_threads(team) if (team > 1)
    for (long k = 0; k < n_flights; ++k) {
      try {
        results[order[k]] = fly(*pointers[k], traces[order[k]]);
      } catch (...) {
        errors[order[k]] = std::current_exception();
      }
    }
    for (const std::exception_ptr& e : errors) {
      if (e) std::rethrow_exception(e);
    }
  } else {
    std::vector<RolloutResult> in_order(n_flights);
    fly_rollouts(pointers.data(), pointers.size(), in_order.data(), threads_);
    for (long k = 0; k < n_flights; ++k) results[order[k]] = in_order[k];
  }
  rollouts_ += n_flights;
  return results;
}

Metrics mean_metrics(std::span<const RolloutResult> flights, const std::vector<int>& used) {
  if (used.size() == 1) return flights[used.front()].metrics;  // Exactly the flight's values.
  Metrics m;
  for (const int s : used) {
    const Metrics& f = flights[s].metrics;
    m.rms_position_error_m += f.rms_position_error_m;
    m.max_position_error_m += f.max_position_error_m;
    m.rms_axis_error_m += f.rms_axis_error_m;
    m.rms_attitude_error_rad += f.rms_attitude_error_rad;
    m.rms_yaw_error_rad += f.rms_yaw_error_rad;
    m.saturation_fraction += f.saturation_fraction;
    m.peak_rotor_speed_rad_s += f.peak_rotor_speed_rad_s;
    m.final_rotor_speed_rad_s += f.final_rotor_speed_rad_s;
    m.chattering_rad_s2 += f.chattering_rad_s2;
    m.control_effort_rad_s += f.control_effort_rad_s;
    m.commanded_tilt_p99_deg += f.commanded_tilt_p99_deg;
    m.commanded_tilt_max_deg += f.commanded_tilt_max_deg;
    m.commanded_tilt_over_limit_fraction += f.commanded_tilt_over_limit_fraction;
    m.commanded_tilt_over_peak_fraction += f.commanded_tilt_over_peak_fraction;
    m.max_yaw_error_rad += f.max_yaw_error_rad;
    m.yaw_error_over_limit_fraction += f.yaw_error_over_limit_fraction;
    m.flown_time_s += f.flown_time_s;
  }
  if (used.empty()) return m;
  const double n = static_cast<double>(used.size());
  m.rms_position_error_m /= n;
  m.max_position_error_m /= n;
  m.rms_axis_error_m /= n;
  m.rms_attitude_error_rad /= n;
  m.rms_yaw_error_rad /= n;
  m.saturation_fraction /= n;
  m.peak_rotor_speed_rad_s /= n;
  m.final_rotor_speed_rad_s /= n;
  m.chattering_rad_s2 /= n;
  m.control_effort_rad_s /= n;
  m.commanded_tilt_p99_deg /= n;
  m.commanded_tilt_max_deg /= n;
  m.commanded_tilt_over_limit_fraction /= n;
  m.commanded_tilt_over_peak_fraction /= n;
  m.max_yaw_error_rad /= n;
  m.yaw_error_over_limit_fraction /= n;
  m.flown_time_s /= n;
  return m;
}

double nominal_saturation_excess(std::span<const RolloutResult> flights,
                                 const CostWeights& weights) {
  if (flights.empty()) return 0.0;
  const double fraction = flights.front().metrics.saturation_fraction;
  const double excess = std::isfinite(fraction) ? fraction - weights.nominal_saturation_limit
                                                : kTermCap * weights.saturation_scale;
  if (!(excess > 0.0)) return 0.0;
  return weights.nominal_saturation_excess * std::min(excess / weights.saturation_scale, kTermCap);
}

Evaluation judge(const Gains& gains, std::span<const RolloutResult> flights,
                 const CostWeights& weights, Aggregate how, double cvar_alpha,
                 std::span<const double> tracking_scales_m, NominalFlight nominal) {
  std::vector<CostTerms> per_scenario(flights.size());
  Evaluation e;
  e.gains = gains;
  CostWeights own = weights;
  for (std::size_t s = 0; s < flights.size(); ++s) {
    if (!tracking_scales_m.empty()) own.tracking_scale_m = tracking_scales_m[s];
    per_scenario[s] = cost_terms(flights[s], own);
    const bool failed = flights[s].status != RolloutStatus::kOk;
    e.failed_flights += failed;
    e.violating_flights += !failed && per_scenario[s].constraint > 0.0;
  }
  e.terms = aggregate(per_scenario, how, cvar_alpha, weights);
  e.metrics = mean_metrics(flights, aggregated_scenarios(per_scenario, how, cvar_alpha));
  // The saturation constraint bounds the mean saturation of the flights combined, so that a
  // heavy plant of a set may saturate more than a light one (a failure outranks it).
  const double saturation =
      saturation_violation(e.metrics.saturation_fraction, weights.max_saturation_fraction);
  if (e.terms.failure == 0.0 && nominal == NominalFlight::kFirst) {
    e.nominal_excess = nominal_saturation_excess(flights, weights);
  }
  if (saturation > 0.0 && e.terms.failure == 0.0) {
    e.terms.constraint = (e.terms.constraint > 0.0 ? e.terms.constraint : weights.constraint_base) +
                         weights.constraint_per_violation * saturation;
  }
  e.cost = e.terms.total() + e.nominal_excess;
  return e;
}

Evaluation Evaluator::combine(const Gains& gains, const RolloutResult* flights) const {
  return judge(gains, {flights, problem_.scenarios.size()}, problem_.weights, problem_.aggregate,
               problem_.cvar_alpha, problem_.tracking_scales_m);
}

std::vector<Evaluation> Evaluator::evaluate(const std::vector<Gains>& candidates,
                                            long first_index) {
  const std::vector<RolloutResult> flights = fly_batch(candidates, first_index);
  const std::size_t n_scenarios = problem_.scenarios.size();
  std::vector<Evaluation> out;
  out.reserve(candidates.size());
  for (std::size_t c = 0; c < candidates.size(); ++c) {
    out.push_back(combine(candidates[c], &flights[c * n_scenarios]));
  }
  return out;
}

std::vector<double> reference_tracking_scales(const TuningProblem& problem, const Gains& reference,
                                              int threads) {
  TuningProblem fixed = problem;
  fixed.tracking_scales_m.clear();
  Evaluator evaluator(fixed, threads);
  const std::vector<RolloutResult> flights = evaluator.fly_batch({reference}, 0);
  const double base = problem.weights.tracking_scale_m;
  std::vector<double> scales;
  for (const RolloutResult& f : flights) {
    const double rms = f.metrics.rms_position_error_m;
    const bool flown = f.status == RolloutStatus::kOk && std::isfinite(rms);
    scales.push_back(flown ? std::max(rms, kReferenceScaleFloor * base) : base);
  }
  return scales;
}

}  // namespace quadtune
