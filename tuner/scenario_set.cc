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
  fraction(r.mass, "perturb-mass");
  fraction(r.inertia, "perturb-inertia");
  fraction(r.thrust_coefficient, "perturb-thrust-coefficient");
  fraction(r.moment_coefficient, "perturb-moment-coefficient");
  fraction(r.motor_time_constant, "perturb-motor-time-constant");
  if (!std::isfinite(r.max_wind_m_s) || r.max_wind_m_s < 0.0) {
    throw std::invalid_argument(
        fmt::format("perturb-wind = {}: must be finite and >= 0", r.max_wind_m_s));
  }
  if (!std::isfinite(r.max_gust_intensity_m_s) || r.max_gust_intensity_m_s < 0.0) {
    throw std::invalid_argument(
        fmt::format("perturb-gust = {}: must be finite and >= 0", r.max_gust_intensity_m_s));
  }
}

std::vector<Scenario> make_scenarios(const Scenario& base, int count, std::uint64_t run_seed,
                                     const PerturbationRanges& r) {
  constexpr std::uint64_t kPlantStream = 1, kFlightStream = 2;
  std::vector<Scenario> scenarios;
  scenarios.reserve(count);
  for (int i = 0; i < count; ++i) {
    Scenario s = base;
    // Scenario 0 keeps the base's seed, so that `simulate --seed` with the same options re-flies
    // it exactly; the others get streams of their own.
    if (i > 0) s.seed = derive_seed({run_seed, kFlightStream, static_cast<std::uint64_t>(i)});
    if (i > 0) {
      RandomEngine engine(derive_seed({run_seed, kPlantStream, static_cast<std::uint64_t>(i)}));
      // The canonical conversion of 53 random bits to [0, 1): the same on every platform.
      auto uniform = [&engine](double lo, double hi) {
        return lo + (hi - lo) * (static_cast<double>(engine() >> 11) * 0x1.0p-53);
      };
      PlantMismatch& m = s.mismatch;
      m.mass_scale *= uniform(1 - r.mass, 1 + r.mass);
      m.inertia_scale *= uniform(1 - r.inertia, 1 + r.inertia);
      m.thrust_coefficient_scale *= uniform(1 - r.thrust_coefficient, 1 + r.thrust_coefficient);
      m.moment_coefficient_scale *= uniform(1 - r.moment_coefficient, 1 + r.moment_coefficient);
      m.motor_time_constant_scale *= uniform(1 - r.motor_time_constant, 1 + r.motor_time_constant);
      const double speed = uniform(0.0, r.max_wind_m_s);
      const double heading = uniform(0.0, 2.0 * M_PI);
      s.disturbances.wind.mean_m_s +=
          Eigen::Vector3d(speed * std::cos(heading), speed * std::sin(heading), 0.0);
      s.disturbances.wind.gust_intensity_m_s += uniform(0.0, r.max_gust_intensity_m_s);
    }
    scenarios.push_back(s);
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

CostTerms aggregate(const std::vector<CostTerms>& per_scenario, Aggregate how, double alpha) {
  const int n = static_cast<int>(per_scenario.size());
  if (n == 0) return {};
  // Scenario indices from worst to best; ties broken by index so the order is total.
  std::vector<int> order(n);
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(),
                   [&](int a, int b) { return per_scenario[a].total() > per_scenario[b].total(); });
  int used = n;
  if (how == Aggregate::kWorst) used = 1;
  if (how == Aggregate::kCvar) used = cvar_count(alpha, n);
  if (how == Aggregate::kMean) std::iota(order.begin(), order.end(), 0);  // Sum in index order.
  CostTerms sum;
  for (int k = 0; k < used; ++k) {
    const CostTerms& t = per_scenario[order[k]];
    sum.tracking += t.tracking;
    sum.heading += t.heading;
    sum.saturation += t.saturation;
    sum.chattering += t.chattering;
    sum.failure += t.failure;
  }
  return {sum.tracking / used, sum.heading / used, sum.saturation / used, sum.chattering / used,
          sum.failure / used};
}

}  // namespace quadtune
