#include "tuner/scenario_set.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>

#include <fmt/format.h>

#include "core/random.h"

namespace quadtune {

void validate(const PerturbationRanges& r) {
  auto fraction = [](double v, const char* name) {
    if (!std::isfinite(v) || v < 0.0 || v >= 1.0) {
      throw std::invalid_argument(fmt::format("{} = {}: must be in [0, 1)", name, v));
    }
  };
  auto non_negative = [](double v, const char* name) {
    if (!std::isfinite(v) || v < 0.0) {
      throw std::invalid_argument(fmt::format("{} = {}: must be finite and >= 0", name, v));
    }
  };
  fraction(r.mass, "perturb-mass");
  fraction(r.inertia, "perturb-inertia");
  fraction(r.thrust_coefficient, "perturb-thrust-coefficient");
  fraction(r.moment_coefficient, "perturb-moment-coefficient");
  fraction(r.motor_time_constant, "perturb-motor-time-constant");
  non_negative(r.max_wind_m_s, "perturb-wind");
  non_negative(r.max_gust_intensity_m_s, "perturb-gust");
  non_negative(r.sensor_noise, "perturb-sensor-noise");
  if (r.max_control_delay_steps < 0 || r.max_control_delay_steps > kMaxControlDelaySteps) {
    throw std::invalid_argument(
        fmt::format("perturb-control-delay = {}: must be an integer in [0, {}]",
                    r.max_control_delay_steps, kMaxControlDelaySteps));
  }
}

const char* to_string(ScenarioStream stream) {
  return stream == ScenarioStream::kTraining ? "training" : "validation";
}

const char* to_string(ScenarioKind kind) {
  switch (kind) {
    case ScenarioKind::kNominal:
      return "nominal";
    case ScenarioKind::kNominalWithSensorNoise:
      return "nominal_with_sensor_noise";
    case ScenarioKind::kHardestCorner:
      return "hardest_corner";
    case ScenarioKind::kPerturbed:
      return "perturbed";
  }
  return "unknown";
}

ScenarioKind scenario_kind(int index, const PerturbationRanges& ranges, ScenarioStream stream) {
  if (index == 0) return ScenarioKind::kNominal;
  const bool noisy_nominal = ranges.sensor_noise > 0.0;
  if (noisy_nominal && index == 1) return ScenarioKind::kNominalWithSensorNoise;
  const int corner = noisy_nominal ? 2 : 1;
  if (stream == ScenarioStream::kTraining && ranges.hardest_corner && index == corner) {
    return ScenarioKind::kHardestCorner;
  }
  return ScenarioKind::kPerturbed;
}

namespace {

// The corner of the ranges' box where the controller has the least authority (make_scenarios).
void move_to_hardest_corner(Scenario& t, const Scenario& base, const PerturbationRanges& r) {
  PlantMismatch& m = t.mismatch;
  m.mass_scale *= 1 + r.mass;
  m.inertia_scale *= 1 + r.inertia;
  m.thrust_coefficient_scale *= 1 - r.thrust_coefficient;
  m.moment_coefficient_scale *= 1 - r.moment_coefficient;
  m.motor_time_constant_scale *= 1 + r.motor_time_constant;
  t.disturbances.wind.mean_m_s += Eigen::Vector3d(r.max_wind_m_s, 0.0, 0.0);
  t.disturbances.wind.gust_intensity_m_s += r.max_gust_intensity_m_s;
  t.disturbances.control_delay_steps =
      std::min(base.disturbances.control_delay_steps + r.max_control_delay_steps,
               kMaxControlDelaySteps);
}

}  // namespace

std::vector<Scenario> make_scenarios(const Scenario& base, int count, std::uint64_t run_seed,
                                     const PerturbationRanges& r, ScenarioStream stream) {
  // Stream tags mixed with the run seed: 1 and 2 draw the training plants and their flights'
  // seeds, 3 and 4 the validation ones.
  const bool training = stream == ScenarioStream::kTraining;
  const std::uint64_t plant_stream = training ? 1 : 3, flight_stream = training ? 2 : 4;
  const OdometryNoise sensor_noise =
      combined_noise(base.disturbances.noise, crazyflie_sensor_noise(), r.sensor_noise);
  std::vector<Scenario> scenarios;
  scenarios.reserve(count);
  for (int i = 0; i < count; ++i) {
    Scenario s = base;
    scenarios.push_back(s);
    // Scenario 0 keeps the base's seed, so that `simulate --seed` with the same options re-flies
    // it exactly; the others get streams of their own.
    if (i == 0) continue;
    Scenario& t = scenarios.back();
    const std::uint64_t index = static_cast<std::uint64_t>(i);
    t.seed = derive_seed({run_seed, flight_stream, index});
    t.disturbances.noise = sensor_noise;
    const ScenarioKind kind = scenario_kind(i, r, stream);
    if (kind == ScenarioKind::kHardestCorner) move_to_hardest_corner(t, base, r);
    if (kind != ScenarioKind::kPerturbed) continue;
    RandomEngine engine(derive_seed({run_seed, plant_stream, index}));
    auto uniform = [&engine](double lo, double hi) { return lo + (hi - lo) * uniform01(engine); };
    PlantMismatch& m = t.mismatch;
    m.mass_scale *= uniform(1 - r.mass, 1 + r.mass);
    m.inertia_scale *= uniform(1 - r.inertia, 1 + r.inertia);
    m.thrust_coefficient_scale *= uniform(1 - r.thrust_coefficient, 1 + r.thrust_coefficient);
    m.moment_coefficient_scale *= uniform(1 - r.moment_coefficient, 1 + r.moment_coefficient);
    m.motor_time_constant_scale *= uniform(1 - r.motor_time_constant, 1 + r.motor_time_constant);
    const double speed = uniform(0.0, r.max_wind_m_s);
    const double heading = uniform(0.0, 2.0 * M_PI);
    t.disturbances.wind.mean_m_s +=
        Eigen::Vector3d(speed * std::cos(heading), speed * std::sin(heading), 0.0);
    t.disturbances.wind.gust_intensity_m_s += uniform(0.0, r.max_gust_intensity_m_s);
    const int delay = std::min(static_cast<int>(uniform(0.0, r.max_control_delay_steps + 1.0)),
                               r.max_control_delay_steps);
    t.disturbances.control_delay_steps =
        std::min(base.disturbances.control_delay_steps + delay, kMaxControlDelaySteps);
  }
  return scenarios;
}

Aggregate parse_aggregate(const std::string& name) {
  if (name == "mean") return Aggregate::kMean;
  if (name == "worst") return Aggregate::kWorst;
  if (name == "cvar") return Aggregate::kCvar;
  throw std::invalid_argument(
      fmt::format("aggregate '{}': must be 'mean', 'worst' or 'cvar'", name));
}

const char* to_string(Aggregate a) {
  switch (a) {
    case Aggregate::kMean:
      return "mean";
    case Aggregate::kWorst:
      return "worst";
    case Aggregate::kCvar:
      return "cvar";
  }
  return "unknown";
}

int cvar_count(double alpha, int n) {
  const double count = std::ceil(alpha * n - 1e-9 * n);
  return std::clamp(static_cast<int>(count), 1, std::max(n, 1));
}

std::vector<int> aggregated_scenarios(const std::vector<CostTerms>& per_scenario, Aggregate how,
                                      double alpha) {
  const int n = static_cast<int>(per_scenario.size());
  std::vector<int> order(n);
  std::iota(order.begin(), order.end(), 0);
  if (how == Aggregate::kMean || n == 0) return order;  // All, in index order.
  // Costliest first, ties broken by index so the order is total.
  std::stable_sort(order.begin(), order.end(),
                   [&](int a, int b) { return per_scenario[a].total() > per_scenario[b].total(); });
  const int used =
      how == Aggregate::kWorst ? 1 : cvar_count(alpha, n);
  order.resize(used);
  return order;
}

CostTerms aggregate(const std::vector<CostTerms>& per_scenario, Aggregate how, double alpha,
                    const CostWeights& weights) {
  const std::vector<int> used = aggregated_scenarios(per_scenario, how, alpha);
  if (used.empty()) return {};
  if (used.size() == 1) return per_scenario[used.front()];
  // The performance terms are averaged. A penalty's base counts once if any scenario incurs it
  // and its graded part is averaged, so the ranking of cost.h holds for the set as it does for
  // one flight: a candidate that violates (or fails) on one plant of many still ranks below
  // every candidate within the constraints on all of them, and more such plants cost more.
  CostTerms sum;
  bool constrained = false, failed = false;
  for (const int k : used) {
    const CostTerms& t = per_scenario[k];
    sum.tracking += t.tracking;
    sum.heading += t.heading;
    sum.saturation += t.saturation;
    sum.chattering += t.chattering;
    if (t.constraint > 0.0) {
      constrained = true;
      sum.constraint += t.constraint - weights.constraint_base;
    }
    if (t.failure > 0.0) {
      failed = true;
      sum.failure += t.failure - weights.failure_base;
    }
  }
  const double n = static_cast<double>(used.size());
  return {.tracking = sum.tracking / n,
          .heading = sum.heading / n,
          .saturation = sum.saturation / n,
          .chattering = sum.chattering / n,
          .constraint = constrained ? weights.constraint_base + sum.constraint / n : 0.0,
          .failure = failed ? weights.failure_base + sum.failure / n : 0.0};
}

}  // namespace quadtune
