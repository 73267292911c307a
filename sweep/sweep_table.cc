#include "sweep/sweep_table.h"

#include <algorithm>
#include <cmath>
#include <memory>
#include <numeric>
#include <stdexcept>

#include <fmt/format.h>

#include "core/trajectory_spec.h"
#include "io/columns.h"
#include "io/controller_options.h"
#include "io/flight_options.h"
#include "io/usage_error.h"
#include "tuner/evaluator.h"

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

// The trajectory point `p` flies (its axis's or the sweep's, times scaled), or null where that is
// the sweep's own as it stands, FlightCommon::trajectory. Throws std::invalid_argument for a time
// scale that leaves no trajectory.
std::shared_ptr<const QuinticTrajectory> point_trajectory(const SweepSettings& s,
                                                          const SweepPoint& p) {
  if (p.trajectory == nullptr && p.time_scale == 1.0) return nullptr;
  const QuinticTrajectory& unscaled = p.trajectory ? *p.trajectory : s.common.trajectory;
  return std::make_shared<const QuinticTrajectory>(
      p.time_scale == 1.0 ? unscaled : time_scaled(unscaled, p.time_scale));
}

}  // namespace

std::vector<FlightCase> point_flights(const SweepSettings& s, std::size_t index) {
  const SweepPoint p = s.grid.point(index, s.base);
  const ScenarioSet set = s.scenarios.make(p.scenario, s.seed, s.stream);
  const std::shared_ptr<const QuinticTrajectory> trajectory = point_trajectory(s, p);
  std::vector<FlightCase> flights;
  flights.reserve(set.scenarios.size());
  for (std::size_t k = 0; k < set.scenarios.size(); ++k) {
    std::shared_ptr<const QuinticTrajectory> own = trajectory;
    if (!set.trajectories[k].empty()) {
      own = std::make_shared<const QuinticTrajectory>(
          scenario_trajectory(trajectory ? *trajectory : s.common.trajectory, set.trajectories[k]));
    }
    flights.push_back({p.gains, set.scenarios[k], p.options, own});
  }
  return flights;
}

int scenarios_per_point(const SweepSettings& s) { return s.scenarios.total(s.stream); }

bool names_scenario_trajectories(const SweepSettings& s) {
  return !s.scenarios.ranges.trajectory_families.empty() &&
         (s.stream == ScenarioStream::kTraining || s.scenarios.held_out.trajectories > 0);
}

void validate_sweep(const SweepSettings& s) {
  const std::size_t points = s.grid.size();
  const std::size_t per_point = static_cast<std::size_t>(scenarios_per_point(s));
  if (points > kMaxSweepFlights / per_point) {
    throw UsageError(fmt::format(
        "the sweep is {} points x {} scenario(s), more than {} flights; use fewer points",
        points == SIZE_MAX ? std::string("too many") : std::to_string(points), per_point,
        kMaxSweepFlights));
  }
  for (std::size_t i = 0; i < points; ++i) {
    const SweepPoint p = s.grid.point(i, s.base);
    // An extra gain means something to its own law only; a gains axis may change the law.
    for (const SweepAxis& axis : s.grid.axes()) {
      for (const SweepVariable* v : axis.variables) {
        if (v->extra_gain == nullptr || v->controller == p.gains.controller) continue;
        const std::string at = s.grid.varies_gains() ? fmt::format(" at sweep point {} ({})", i,
                                                                   point_description(s.grid, i))
                                                     : "";
        check_gain_belongs(v->name, p.gains.controller,
                           fmt::format("option 'vary' = '{}'{}", axis.spec, at));
      }
    }
    try {
      validate(p.gains);
      validate(p.scenario.mismatch);
      validate(p.scenario.disturbances);
      validate(p.options);
      if (!(p.time_scale >= kMinTimeScale && p.time_scale <= kMaxTimeScale)) {
        throw std::invalid_argument(fmt::format("time-scale = {}: must be in [{}, {}]",
                                                p.time_scale, kMinTimeScale, kMaxTimeScale));
      }
      const std::shared_ptr<const QuinticTrajectory> own = point_trajectory(s, p);
      const QuinticTrajectory& trajectory = own ? *own : s.common.trajectory;
      if (const std::string problem = waypoint_limits_problem(trajectory.waypoints());
          !problem.empty()) {
        throw std::invalid_argument(problem);
      }
      if (!(trajectory.end_time() + p.options.hold_s <= kMaxFlightSeconds)) {
        throw std::invalid_argument(fmt::format(
            "the flight, last waypoint at {} s plus the hold of {} s, must be at most {} s",
            trajectory.end_time(), p.options.hold_s, kMaxFlightSeconds));
      }
    } catch (const std::invalid_argument& e) {
      throw UsageError(
          fmt::format("sweep point {} ({}): {}", i, point_description(s.grid, i), e.what()));
    }
  }
}

SweepRow combine_point(const Gains& gains, const std::vector<RolloutResult>& flights,
                       const CostWeights& weights, Aggregate how, double cvar_alpha,
                       NominalFlight nominal) {
  const Evaluation e = judge(gains, flights, weights, how, cvar_alpha, {}, nominal);
  SweepRow row;
  row.gains = gains;
  row.cost = e.terms;
  row.nominal_excess = e.nominal_excess;
  row.metrics = e.metrics;
  row.failed_flights = e.failed_flights;
  for (const RolloutResult& f : flights) {
    if (f.status == RolloutStatus::kOk) continue;
    row.status = f.status;  // The first failed scenario's.
    row.reason = f.reason;
    row.failure_time_s = f.failure_time_s;
    break;
  }
  return row;
}

// The plant parts of the flights' common inputs for a point: its plant axis's plant, or the
// flight's.
FlightCommon common_for(const SweepSettings& s, const SweepPoint& p) {
  FlightCommon common = s.common;
  if (p.plant != nullptr) {
    common.crazys = p.plant->crazys;
    common.plant_vehicle = p.plant->vehicle;
  }
  return common;
}

std::vector<SweepRow> fly_sweep(const SweepSettings& s, int threads,
                                const std::function<void(std::size_t)>& progress) {
  const std::size_t points = s.grid.size();
  const std::size_t per_point = static_cast<std::size_t>(scenarios_per_point(s));
  const std::size_t batch_points = std::max<std::size_t>(1, kBatchFlights / per_point);
  std::vector<SweepRow> rows;
  rows.reserve(points);
  for (std::size_t first = 0, last = 0; first < points; first = last) {
    // A batch shares one plant: it ends early where a plant axis changes the plant.
    const PlantDescription* plant = s.grid.point(first, s.base).plant;
    last = first + 1;
    while (last < std::min(points, first + batch_points) &&
           s.grid.point(last, s.base).plant == plant) {
      ++last;
    }
    std::vector<FlightCase> flights;
    flights.reserve((last - first) * per_point);
    for (std::size_t i = first; i < last; ++i) {
      const std::vector<FlightCase> f = point_flights(s, i);
      flights.insert(flights.end(), f.begin(), f.end());
    }
    const std::vector<RolloutResult> results =
        fly_flights(common_for(s, s.grid.point(first, s.base)), flights, threads);
    for (std::size_t i = first; i < last; ++i) {
      const std::size_t at = (i - first) * per_point;
      const auto begin = results.begin() + static_cast<long>(at);
      if (!s.per_scenario) {
        const std::vector<RolloutResult> own(begin, begin + static_cast<long>(per_point));
        rows.push_back(combine_point(flights[at].gains, own, s.weights, s.scenarios.aggregate,
                                     s.scenarios.cvar_alpha));
        continue;
      }
      const ScenarioSet set = s.scenarios.make(s.grid.point(i, s.base).scenario, s.seed, s.stream);
      for (std::size_t k = 0; k < per_point; ++k) {
        // The nominal plant's row pays its budget; a perturbed or held-out plant's does not.
        SweepRow row = combine_point(
            flights[at + k].gains, {results[at + k]}, s.weights, Aggregate::kMean, 1.0,
            set.kinds[k] == ScenarioKind::kNominal ? NominalFlight::kFirst : NominalFlight::kNone);
        row.scenario_index = static_cast<int>(k);
        row.scenario = flights[at + k].scenario;
        row.scenario_kind = set.kinds[k];
        row.scenario_trajectory = set.trajectories[k];
        rows.push_back(row);
      }
    }
    if (progress) progress(last);
  }
  return rows;
}

std::optional<ControllerKind> table_controller(const SweepSettings& s) {
  if (const auto varied = s.grid.varied_controller()) return varied;
  if (!s.grid.varies_gains() && s.base.gains.controller != ControllerKind::kSeed) {
    return s.base.gains.controller;
  }
  return std::nullopt;
}

std::vector<std::string> sweep_columns(const SweepSettings& s) {
  const SweepGrid& grid = s.grid;
  const bool per_scenario = s.per_scenario;
  std::vector<std::string> columns = {"point"};
  for (const SweepAxis& a : grid.axes()) columns.push_back(a.column);
  if (per_scenario) {
    for (const char* name :
         {"scenario", "scenario_kind", "scenario_mass_scale", "scenario_inertia_scale",
          "scenario_thrust_coefficient_scale", "scenario_moment_coefficient_scale",
          "scenario_motor_time_constant_scale", "scenario_wind_x_m_s", "scenario_wind_y_m_s",
          "scenario_gust_intensity_m_s", "scenario_control_delay", "scenario_noise_position_m",
          "scenario_noise_velocity_m_s", "scenario_noise_attitude_rad", "scenario_noise_rate_rad_s",
          "scenario_seed"}) {
      columns.emplace_back(name);
    }
    if (names_scenario_trajectories(s)) columns.emplace_back("scenario_trajectory");
  }
  for (const char* name : {"status", "failure_reason", "failure_time_s", "failed_flights"}) {
    columns.emplace_back(name);
  }
  for (const MetricColumn& c : metric_columns()) columns.emplace_back(c.name);
  columns.emplace_back(kCostColumn);
  for (const CostTermColumn& c : cost_term_columns()) columns.emplace_back(c.name);
  columns.emplace_back(kNominalExcessColumn);
  for (const std::string_view g : gain_names()) columns.push_back(gain_column(g));
  if (const auto law = table_controller(s)) {
    for (const ExtraGainSpec& spec : extra_gain_specs(*law)) {
      columns.push_back(gain_column(spec.name));
    }
  }
  return columns;
}

std::string sweep_csv(const SweepSettings& s, const std::vector<SweepRow>& rows,
                      const std::vector<std::string>& comment_lines) {
  std::string out;
  for (const std::string& line : comment_lines) out += "# " + line + "\n";
  out += fmt::format("{}\n", fmt::join(sweep_columns(s), ","));
  const auto law = table_controller(s);
  const std::size_t extra = law ? extra_gain_specs(*law).size() : 0;
  const std::size_t per_row = s.per_scenario ? static_cast<std::size_t>(scenarios_per_point(s)) : 1;
  const bool trajectory_column = s.per_scenario && names_scenario_trajectories(s);
  for (std::size_t j = 0; j < rows.size(); ++j) {
    const SweepRow& r = rows[j];
    const std::size_t i = j / per_row;  // The point.
    out += std::to_string(i);
    const std::vector<std::size_t> c = s.grid.coordinates(i);
    for (std::size_t a = 0; a < c.size(); ++a) out += "," + s.grid.axes()[a].labels[c[a]];
    if (s.per_scenario) {
      const PlantMismatch& pm = r.scenario.mismatch;
      const WindConfig& w = r.scenario.disturbances.wind;
      const OdometryNoise& n = r.scenario.disturbances.noise;
      out += fmt::format(
          ",{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}", r.scenario_index,
          to_string(r.scenario_kind), pm.mass_scale, pm.inertia_scale, pm.thrust_coefficient_scale,
          pm.moment_coefficient_scale, pm.motor_time_constant_scale, w.mean_m_s.x(), w.mean_m_s.y(),
          w.gust_intensity_m_s, r.scenario.disturbances.control_delay_steps, n.position_m,
          n.velocity_m_s, n.attitude_rad, n.rate_rad_s, r.scenario.seed);
      // The spec as drawn, or the point's own trajectory; specs hold no commas.
      if (trajectory_column) {
        out += "," + (r.scenario_trajectory.empty() ? std::string("own") : r.scenario_trajectory);
      }
    }
    // Shortest round-trip formatting: the same doubles always print the same text.
    out += fmt::format(",{},{},{},{}", to_string(r.status), to_string(r.reason), r.failure_time_s,
                       r.failed_flights);
    Metrics metrics = r.metrics;  // The column accessors take a mutable value.
    for (const MetricColumn& c : metric_columns()) out += fmt::format(",{}", c.field(metrics));
    out += fmt::format(",{}", r.total_cost());
    for (const CostTermColumn& c : cost_term_columns()) out += fmt::format(",{}", r.cost.*c.term);
    out += fmt::format(",{}", r.nominal_excess);
    for (const double g : r.gains.to_array()) out += fmt::format(",{}", g);
    for (std::size_t k = 0; k < extra; ++k) out += fmt::format(",{}", r.gains.extra[k]);
    out += "\n";
  }
  return out;
}

}  // namespace quadtune
