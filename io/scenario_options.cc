#include "io/scenario_options.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

#include "io/usage_error.h"
#include "core/text_fields.h"

namespace quadtune {

namespace {

std::vector<std::string> split_families(const std::string& list) {
  return list.empty() ? std::vector<std::string>{} : split_trimmed(list, ',');
}

}  // namespace

PerturbationRanges widened(const PerturbationRanges& r, double scale) {
  PerturbationRanges w = r;
  for (double* half : {&w.mass, &w.inertia, &w.thrust_coefficient, &w.moment_coefficient,
                       &w.motor_time_constant}) {
    *half = std::min(*half * scale, 0.9);
  }
  w.max_wind_m_s *= scale;
  w.max_gust_intensity_m_s *= scale;
  w.sensor_noise *= scale;
  w.max_control_delay_steps = std::min(
      static_cast<int>(std::lround(r.max_control_delay_steps * scale)), kMaxControlDelaySteps);
  return w;
}

ScenarioSet ScenarioSetOptions::make(const Scenario& base, std::uint64_t seed,
                                     ScenarioStream stream) const {
  return make_scenario_set(base, count, seed, ranges, stream,
                           stream == ScenarioStream::kValidation ? held_out : HeldOutGroups{});
}

po::options_description scenario_set_options(int default_count) {
  const PerturbationRanges r;
  const auto families_check = [](const std::string& token, std::string&) {
    try {
      validate_trajectory_families(split_families(token));
    } catch (const std::invalid_argument& e) {
      return std::string("must be comma-separated trajectory families: ") + e.what();
    }
    return std::string();
  };
  const Range half_range = Range::closed_open(0.0, 1.0);
  po::options_description d("Scenarios");
  // clang-format off
  d.add_options()
    ("scenarios", integer(1, kMaxScenarios)->default_value(default_count),
     "plants per evaluation: 1 is the nominal plant, 2 adds it with a Crazyflie's sensor noise, "
     "3 the hardest corner of the ranges (training only), more add perturbed copies")
    ("aggregate", one_of({"mean", "worst", "cvar"})->default_value("mean"),
     "combine scenario costs by mean, worst or cvar")
    ("cvar-alpha", number(Range::open_closed(0.0, 1.0))->default_value(0.25),
     "share of worst scenarios CVaR averages")
    ("perturb-mass", number(half_range)->default_value(r.mass), "mass half-range (relative)")
    ("perturb-inertia", number(half_range)->default_value(r.inertia), "inertia half-range")
    ("perturb-thrust-coefficient", number(half_range)->default_value(r.thrust_coefficient),
     "kF half-range")
    ("perturb-moment-coefficient", number(half_range)->default_value(r.moment_coefficient),
     "kM half-range")
    ("perturb-motor-time-constant", number(half_range)->default_value(r.motor_time_constant),
     "motor time constant half-range")
    ("perturb-wind", number(Range::closed(0.0, 100.0))->default_value(r.max_wind_m_s),
     "largest steady horizontal wind (m/s)")
    ("perturb-gust", number(Range::closed(0.0, 100.0))->default_value(r.max_gust_intensity_m_s),
     "largest gust intensity (m/s)")
    ("perturb-control-delay", integer(0, kMaxControlDelaySteps)->default_value(r.max_control_delay_steps),
     "largest control delay (control periods, uniform from 0; Gazebo's motor plugin lags one "
     "step)")
    ("perturb-sensor-noise", number(Range::closed(0.0, 100.0))->default_value(r.sensor_noise),
     "scale of a Crazyflie's sensor noise (0.5 mm, 5 mm/s, 1 mrad, 5 mrad/s) added to every "
     "scenario but the nominal one; 0 for none")
    ("trajectory-families", text(families_check),
     "trajectory families the perturbed training plants fly in turn, comma-separated: "
     "trajectory specs whose numbers may be ranges LO..HI, e.g. "
     "base:time-scale=0.5..1.2,step:dx=-1..1:duration=0.5..8 ('base' is --trajectory); "
     "held-out validation trajectories are drawn from them too (default: none, every plant "
     "flies --trajectory)")
    ("validation-trajectories", integer(0, kMaxScenarios)->default_value(0),
     "held-out trajectories, drawn from --trajectory-families, that the validation flies on the "
     "nominal plant")
    ("validation-wide-plants", integer(0, kMaxScenarios)->default_value(0),
     "held-out plants from a box --wide-scale times as wide as the training box, that the "
     "validation flies on --trajectory")
    ("wide-scale", number(Range::closed(1.0, 100.0))->default_value(2.0),
     "how much wider than the training box the wide plants' box is (half-widths, wind, gust, "
     "delay and sensor noise; half-widths at most 0.9)")
    ("no-hardest-corner", switch_value(false),
     "draw every perturbed training plant at random (default: the first one is the box's "
     "hardest corner: mass, inertia, motor lag and delay at their largest, kF and kM at their "
     "smallest)");
  // clang-format on
  return d;
}

ScenarioSetOptions read_scenario_set_options(const po::variables_map& vm) {
  // The checked option types have range-checked every value as it was parsed; these checks
  // repeat the ranges for callers that fill `vm` another way.
  ScenarioSetOptions s;
  s.count = vm["scenarios"].as<int>();
  if (s.count < 1 || s.count > kMaxScenarios) {
    throw UsageError(fmt::format("option 'scenarios' = {}: must be an integer in [1, {}]", s.count,
                                 kMaxScenarios));
  }
  PerturbationRanges& r = s.ranges;
  r.mass = vm["perturb-mass"].as<double>();
  r.inertia = vm["perturb-inertia"].as<double>();
  r.thrust_coefficient = vm["perturb-thrust-coefficient"].as<double>();
  r.moment_coefficient = vm["perturb-moment-coefficient"].as<double>();
  r.motor_time_constant = vm["perturb-motor-time-constant"].as<double>();
  r.max_wind_m_s = vm["perturb-wind"].as<double>();
  r.max_gust_intensity_m_s = vm["perturb-gust"].as<double>();
  r.max_control_delay_steps = vm["perturb-control-delay"].as<int>();
  r.sensor_noise = vm["perturb-sensor-noise"].as<double>();
  r.hardest_corner = !vm["no-hardest-corner"].as<bool>();
  if (vm.count("trajectory-families")) {
    r.trajectory_families = split_families(vm["trajectory-families"].as<std::string>());
  }
  try {
    validate(r);
    validate_trajectory_families(r.trajectory_families);
  } catch (const std::invalid_argument& e) {
    throw UsageError(fmt::format("option {}", e.what()));
  }
  HeldOutGroups& h = s.held_out;
  h.trajectories =
      vm.count("validation-trajectories") ? vm["validation-trajectories"].as<int>() : 0;
  h.wide_plants = vm.count("validation-wide-plants") ? vm["validation-wide-plants"].as<int>() : 0;
  h.families = r.trajectory_families;
  const double wide_scale = vm.count("wide-scale") ? vm["wide-scale"].as<double>() : 2.0;
  h.wide = widened(r, wide_scale);
  if (h.trajectories > 0 && h.families.empty()) {
    throw UsageError(
        fmt::format("option 'validation-trajectories' = {}: held-out trajectories are drawn from "
                    "--trajectory-families, which names none",
                    h.trajectories));
  }
  const std::string aggregate = vm["aggregate"].as<std::string>();
  try {
    s.aggregate = parse_aggregate(aggregate);
  } catch (const std::invalid_argument&) {
    throw UsageError(fmt::format("option 'aggregate' = {}: must be 'mean', 'worst' or 'cvar'",
                                 quote(aggregate)));
  }
  s.cvar_alpha = vm["cvar-alpha"].as<double>();
  if (!(s.cvar_alpha > 0.0 && s.cvar_alpha <= 1.0)) {
    throw UsageError(
        fmt::format("option 'cvar-alpha' = {}: must be a number in (0, 1]", s.cvar_alpha));
  }
  return s;
}

}  // namespace quadtune
