#include "cli/sweep_table.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>

#include <fmt/format.h>

#include "cli/usage_error.h"

namespace quadtune {

namespace {

// Points flown per batch: enough flights to keep every thread busy, few enough to report
// progress and keep memory flat.
constexpr std::size_t kBatchFlights = 256;

std::string point_description(const SweepGrid& grid, std::size_t index) {
  const std::vector<std::size_t> c = grid.coordinates(index);
  std::string text;
  for (std::size_t a = 0; a < c.size(); ++a) {
    text += fmt::format("{}{} = {}", a == 0 ? "" : ", ", grid.axes()[a].column,
                        grid.axes()[a].labels[c[a]]);
  }
  return text;
}

Metrics mean_metrics(const std::vector<RolloutResult>& flights, const std::vector<int>& used) {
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
    m.flown_time_s += f.flown_time_s;
  }
  if (used.size() == 1) return m;  // Exactly the flight's values.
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
  m.flown_time_s /= n;
  return m;
}

}  // namespace

std::vector<FlightCase> point_flights(const SweepSettings& s, std::size_t index) {
  const SweepPoint p = s.grid.point(index, s.base);
  const std::vector<Scenario> scenarios =
      make_scenarios(p.scenario, s.scenarios.count, s.seed, s.scenarios.ranges);
  std::vector<FlightCase> flights;
  flights.reserve(scenarios.size());
  for (const Scenario& scenario : scenarios) flights.push_back({p.gains, scenario, p.options});
  return flights;
}

void validate_sweep(const SweepSettings& s) {
  const std::size_t points = s.grid.size();
  const std::size_t per_point = static_cast<std::size_t>(s.scenarios.count);
  if (points > kMaxSweepFlights / per_point) {
    throw UsageError(fmt::format(
        "the sweep is {} points x {} scenario(s), more than {} flights; use fewer points",
        points == SIZE_MAX ? std::string("too many") : std::to_string(points), per_point,
        kMaxSweepFlights));
  }
  for (std::size_t i = 0; i < points; ++i) {
    const SweepPoint p = s.grid.point(i, s.base);
    try {
      validate(p.gains);
      validate(p.scenario.mismatch);
      validate(p.scenario.disturbances);
      validate(p.options);
    } catch (const std::invalid_argument& e) {
      throw UsageError(
          fmt::format("sweep point {} ({}): {}", i, point_description(s.grid, i), e.what()));
    }
  }
}

std::vector<int> aggregated_scenarios(const std::vector<CostTerms>& per_scenario, Aggregate how,
                                      double cvar_alpha) {
  const int n = static_cast<int>(per_scenario.size());
  std::vector<int> order(n);
  std::iota(order.begin(), order.end(), 0);
  if (how == Aggregate::kMean || n == 0) return order;
  // As aggregate() ranks them: costliest first, ties by index.
  std::stable_sort(order.begin(), order.end(),
                   [&](int a, int b) { return per_scenario[a].total() > per_scenario[b].total(); });
  const int used = how == Aggregate::kWorst ? 1 : cvar_count(cvar_alpha, n);
  order.resize(used);
  return order;
}

SweepRow combine_point(const Gains& gains, const std::vector<RolloutResult>& flights,
                       const CostWeights& weights, Aggregate how, double cvar_alpha) {
  SweepRow row;
  row.gains = gains;
  std::vector<CostTerms> per_scenario;
  per_scenario.reserve(flights.size());
  for (const RolloutResult& f : flights) {
    per_scenario.push_back(cost_terms(f, weights));
    if (f.status == RolloutStatus::kOk) continue;
    if (row.failed_flights++ == 0) {
      row.status = f.status;
      row.reason = f.reason;
      row.failure_time_s = f.failure_time_s;
    }
  }
  row.cost = aggregate(per_scenario, how, cvar_alpha);
  row.metrics = mean_metrics(flights, aggregated_scenarios(per_scenario, how, cvar_alpha));
  return row;
}

std::vector<SweepRow> fly_sweep(const SweepSettings& s, int threads,
                                const std::function<void(std::size_t)>& progress) {
  const std::size_t points = s.grid.size();
  const std::size_t per_point = static_cast<std::size_t>(s.scenarios.count);
  const std::size_t batch_points = std::max<std::size_t>(1, kBatchFlights / per_point);
  std::vector<SweepRow> rows;
  rows.reserve(points);
  for (std::size_t first = 0; first < points; first += batch_points) {
    const std::size_t last = std::min(points, first + batch_points);
    std::vector<FlightCase> flights;
    flights.reserve((last - first) * per_point);
    for (std::size_t i = first; i < last; ++i) {
      const std::vector<FlightCase> f = point_flights(s, i);
      flights.insert(flights.end(), f.begin(), f.end());
    }
    const std::vector<RolloutResult> results = fly_flights(s.common, flights, threads);
    for (std::size_t i = first; i < last; ++i) {
      const std::size_t at = (i - first) * per_point;
      const auto begin = results.begin() + static_cast<long>(at);
      if (!s.per_scenario) {
        const std::vector<RolloutResult> own(begin, begin + static_cast<long>(per_point));
        rows.push_back(combine_point(flights[at].gains, own, s.weights, s.scenarios.aggregate,
                                     s.scenarios.cvar_alpha));
        continue;
      }
      for (std::size_t k = 0; k < per_point; ++k) {
        SweepRow row = combine_point(flights[at + k].gains, {results[at + k]}, s.weights,
                                     Aggregate::kMean, 1.0);
        row.scenario_index = static_cast<int>(k);
        row.scenario = flights[at + k].scenario;
        rows.push_back(row);
      }
    }
    if (progress) progress(last);
  }
  return rows;
}

std::vector<std::string> sweep_columns(const SweepGrid& grid, bool per_scenario) {
  std::vector<std::string> columns = {"point"};
  for (const SweepAxis& a : grid.axes()) columns.push_back(a.column);
  if (per_scenario) {
    for (const char* name :
         {"scenario", "scenario_mass_scale", "scenario_inertia_scale",
          "scenario_thrust_coefficient_scale", "scenario_moment_coefficient_scale",
          "scenario_motor_time_constant_scale", "scenario_wind_x_m_s", "scenario_wind_y_m_s",
          "scenario_gust_intensity_m_s", "scenario_seed"}) {
      columns.emplace_back(name);
    }
  }
  for (const char* name : {"status",
                           "failure_reason",
                           "failure_time_s",
                           "failed_flights",
                           "flown_time_s",
                           "rms_position_error_m",
                           "max_position_error_m",
                           "rms_error_x_m",
                           "rms_error_y_m",
                           "rms_error_z_m",
                           "rms_attitude_error_rad",
                           "rms_yaw_error_rad",
                           "saturation_fraction",
                           "peak_rotor_speed_rad_s",
                           "final_rotor_speed_rad_s",
                           "chattering",
                           "control_effort_rad_s",
                           "cost",
                           "cost_tracking",
                           "cost_heading",
                           "cost_saturation",
                           "cost_chattering",
                           "cost_failure"}) {
    columns.emplace_back(name);
  }
  for (const std::string_view g : gain_names()) columns.push_back(fmt::format("gain_{}", g));
  return columns;
}

std::string sweep_csv(const SweepSettings& s, const std::vector<SweepRow>& rows,
                      const std::vector<std::string>& comment_lines) {
  std::string out;
  for (const std::string& line : comment_lines) out += "# " + line + "\n";
  out += fmt::format("{}\n", fmt::join(sweep_columns(s.grid, s.per_scenario), ","));
  const std::size_t per_row = s.per_scenario ? static_cast<std::size_t>(s.scenarios.count) : 1;
  for (std::size_t j = 0; j < rows.size(); ++j) {
    const SweepRow& r = rows[j];
    const Metrics& m = r.metrics;
    const std::size_t i = j / per_row;  // The point.
    out += std::to_string(i);
    const std::vector<std::size_t> c = s.grid.coordinates(i);
    for (std::size_t a = 0; a < c.size(); ++a) out += "," + s.grid.axes()[a].labels[c[a]];
    if (s.per_scenario) {
      const PlantMismatch& pm = r.scenario.mismatch;
      const WindConfig& w = r.scenario.disturbances.wind;
      out += fmt::format(",{},{},{},{},{},{},{},{},{},{}", r.scenario_index, pm.mass_scale,
                         pm.inertia_scale, pm.thrust_coefficient_scale, pm.moment_coefficient_scale,
                         pm.motor_time_constant_scale, w.mean_m_s.x(), w.mean_m_s.y(),
                         w.gust_intensity_m_s, r.scenario.seed);
    }
    // Shortest round-trip formatting: the same doubles always print the same text.
    out += fmt::format(",{},{},{},{},{}", to_string(r.status), to_string(r.reason),
                       r.failure_time_s, r.failed_flights, m.flown_time_s);
    out += fmt::format(",{},{},{},{},{},{},{},{},{},{},{},{}", m.rms_position_error_m,
                       m.max_position_error_m, m.rms_axis_error_m.x(), m.rms_axis_error_m.y(),
                       m.rms_axis_error_m.z(), m.rms_attitude_error_rad, m.rms_yaw_error_rad,
                       m.saturation_fraction, m.peak_rotor_speed_rad_s, m.final_rotor_speed_rad_s,
                       m.chattering_rad_s2, m.control_effort_rad_s);
    out += fmt::format(",{},{},{},{},{},{}", r.cost.total(), r.cost.tracking, r.cost.heading,
                       r.cost.saturation, r.cost.chattering, r.cost.failure);
    for (const double g : r.gains.to_array()) out += fmt::format(",{}", g);
    out += "\n";
  }
  return out;
}

}  // namespace quadtune
