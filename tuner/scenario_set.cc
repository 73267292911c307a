#include "tuner/scenario_set.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>

#include <fmt/format.h>

#include "core/random.h"
#include "core/text_fields.h"
#include "core/trajectory_spec.h"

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
    case ScenarioKind::kHeldOutTrajectory:
      return "held_out_trajectory";
    case ScenarioKind::kWidePlant:
      return "wide_plant";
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
  t.disturbances.control_delay_steps = std::min(
      base.disturbances.control_delay_steps + r.max_control_delay_steps, kMaxControlDelaySteps);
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
  const int used = how == Aggregate::kWorst ? 1 : cvar_count(alpha, n);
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

namespace quadtune {

namespace {

constexpr const char* kBase = "base";

bool names_base(const std::string& family) { return split_trimmed(family, ':').front() == kBase; }

// The base's family as a handout family, whose time-scale key it shares: "base:time-scale=..."
// reads "handout:time-scale=...".
std::string as_handout(const std::string& family) {
  return "handout" + family.substr(std::string(kBase).size());
}

// A spec drawn from `family` with its own stream.
std::string draw(const std::string& family, std::uint64_t seed) {
  RandomEngine engine(seed);
  if (!names_base(family)) return draw_trajectory_spec(family, engine);
  const std::string drawn = draw_trajectory_spec(as_handout(family), engine);
  return drawn == "handout" ? "" : kBase + drawn.substr(std::string("handout").size());
}

}  // namespace

void validate_trajectory_families(const std::vector<std::string>& families) {
  for (const std::string& family : families) {
    std::string problem;
    if (names_base(family)) {
      const std::vector<std::string> fields = split_trimmed(family, ':');
      for (std::size_t i = 1; i < fields.size(); ++i) {
        if (fields[i].rfind("time-scale=", 0) != 0) {
          problem =
              fmt::format("'{}' is not a key of base, which takes time-scale only", fields[i]);
        }
      }
      if (problem.empty()) problem = trajectory_family_problem(as_handout(family));
    } else {
      problem = trajectory_family_problem(family);
    }
    if (!problem.empty()) {
      throw std::invalid_argument(fmt::format("trajectory family '{}': {}", family, problem));
    }
  }
}

void validate(const HeldOutGroups& g) {
  if (g.trajectories < 0 || g.wide_plants < 0) {
    throw std::invalid_argument("held-out groups: counts must be >= 0");
  }
  if (g.trajectories > 0 && g.families.empty()) {
    throw std::invalid_argument("held-out trajectories need trajectory families to draw them from");
  }
  validate_trajectory_families(g.families);
  validate(g.wide);
}

bool ScenarioSet::any_trajectory() const {
  return std::any_of(trajectories.begin(), trajectories.end(),
                     [](const std::string& t) { return !t.empty(); });
}

ScenarioSet make_scenario_set(const Scenario& base, int count, std::uint64_t run_seed,
                              const PerturbationRanges& ranges, ScenarioStream stream,
                              const HeldOutGroups& held_out) {
  const bool training = stream == ScenarioStream::kTraining;
  // Stream tags beside make_scenarios' 1-4: 5 and 6 draw the trajectories, 7 and 8 the wide
  // plants (and their flights' seeds in make_scenarios' manner).
  const std::uint64_t trajectory_stream = training ? 5 : 6;
  ScenarioSet set;
  set.scenarios = make_scenarios(base, count, run_seed, ranges, stream);
  int perturbed = 0;
  for (int i = 0; i < count; ++i) {
    const ScenarioKind kind = scenario_kind(i, ranges, stream);
    set.kinds.push_back(kind);
    std::string trajectory;
    if (training && kind == ScenarioKind::kPerturbed && !ranges.trajectory_families.empty()) {
      const std::string& family =
          ranges.trajectory_families[perturbed % ranges.trajectory_families.size()];
      trajectory =
          draw(family, derive_seed({run_seed, trajectory_stream, static_cast<std::uint64_t>(i)}));
    }
    perturbed += kind == ScenarioKind::kPerturbed;
    set.trajectories.push_back(trajectory);
  }
  for (int k = 0; k < held_out.trajectories; ++k) {
    set.scenarios.push_back(base);
    set.kinds.push_back(ScenarioKind::kHeldOutTrajectory);
    const std::string& family = held_out.families[k % held_out.families.size()];
    set.trajectories.push_back(draw(
        family, derive_seed({run_seed, trajectory_stream, static_cast<std::uint64_t>(count + k)})));
  }
  if (held_out.wide_plants > 0) {
    // The wide plants are a set of their own from streams of their own: draws 1.. of a set
    // whose ranges are the wide box, with no nominal scenarios (those are above).
    PerturbationRanges wide = held_out.wide;
    wide.hardest_corner = false;
    const double noise = wide.sensor_noise;
    wide.sensor_noise = 0.0;  // No noisy nominal among them: every one is a perturbed plant.
    const std::vector<Scenario> drawn =
        make_scenarios(base, held_out.wide_plants + 1, derive_seed({run_seed, training ? 7u : 8u}),
                       wide, ScenarioStream::kValidation);
    const OdometryNoise sensor_noise =
        combined_noise(base.disturbances.noise, crazyflie_sensor_noise(), noise);
    for (int k = 1; k <= held_out.wide_plants; ++k) {
      Scenario s = drawn[k];
      s.disturbances.noise = sensor_noise;
      set.scenarios.push_back(s);
      set.kinds.push_back(ScenarioKind::kWidePlant);
      set.trajectories.push_back("");
    }
  }
  return set;
}

QuinticTrajectory scenario_trajectory(const QuinticTrajectory& base, const std::string& spec) {
  if (spec.empty()) return base;
  if (!names_base(spec)) return trajectory_from_spec(spec);
  const std::vector<std::string> fields = split_trimmed(spec, ':');
  double scale = 1.0;
  for (std::size_t i = 1; i < fields.size(); ++i) {
    scale = std::stod(fields[i].substr(std::string("time-scale=").size()));
  }
  return scale == 1.0 ? base : time_scaled(base, scale);
}

}  // namespace quadtune
