#include "sweep/sweep_grid.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <utility>

#include <fmt/format.h>

#include "io/flight_options.h"
#include "io/option_parsing.h"
#include "io/usage_error.h"
#include "core/text_fields.h"
#include "core/trajectory_spec.h"

namespace quadtune {

namespace {

template <int I>
void set_gain(SweepPoint& p, double v) {
  auto values = p.gains.to_array();
  values[I] = v;
  assign_shared_gains(p.gains, values);
}

template <std::size_t I>
void set_extra_gain(SweepPoint& p, double v) {
  p.gains.extra[I] = v;
}

template <std::size_t... I>
constexpr std::array<void (*)(SweepPoint&, double), sizeof...(I)> extra_gain_setters(
    std::index_sequence<I...>) {
  return {&set_extra_gain<I>...};
}

// Every law's own gains, as the options call them. Which law a point flies is known only per
// point (a gains axis may change it), so validate_sweep checks that each point has the gain.
std::vector<SweepVariable> extra_gain_variables() {
  constexpr auto setters = extra_gain_setters(std::make_index_sequence<kMaxExtraGains>());
  std::vector<SweepVariable> v;
  for (const ControllerKind kind : all_controller_kinds()) {
    const auto specs = extra_gain_specs(kind);
    for (std::size_t i = 0; i < specs.size(); ++i) {
      v.push_back({specs[i].name.data(),
                   fmt::format("{} controller: {}", to_string(kind), specs[i].name), false, false,
                   setters[i], &specs[i], kind});
    }
  }
  return v;
}

// The numeric variables. Gains first, in index order, then every law's extra gains, then the
// flight options under their option names.
std::vector<SweepVariable> make_variables() {
  std::vector<SweepVariable> v = {
      {"kp", "outer-loop proportional gain", false, false, set_gain<0>},
      {"kd", "outer-loop derivative gain", false, false, set_gain<1>},
      {"k1", "switching gain, z", false, false, set_gain<2>},
      {"k2", "switching gain, roll", false, false, set_gain<3>},
      {"k3", "switching gain, pitch", false, false, set_gain<4>},
      {"k4", "switching gain, yaw", false, false, set_gain<5>},
      {"lambda1", "surface slope, z", false, false, set_gain<6>},
      {"lambda2", "surface slope, roll", false, false, set_gain<7>},
      {"lambda3", "surface slope, pitch", false, false, set_gain<8>},
      {"lambda4", "surface slope, yaw", false, false, set_gain<9>},
      {"b1", "boundary layer, z", false, false, set_gain<10>},
      {"b2", "boundary layer, roll", false, false, set_gain<11>},
      {"b3", "boundary layer, pitch", false, false, set_gain<12>},
      {"b4", "boundary layer, yaw", false, false, set_gain<13>},
  };
  // clang-format off
  const std::vector<SweepVariable> flight = {
    {"mass-scale", "plant mass / model mass", false, false,
     [](SweepPoint& p, double x) { p.scenario.mismatch.mass_scale = x; }},
    {"inertia-scale", "plant inertia / model inertia", false, false,
     [](SweepPoint& p, double x) { p.scenario.mismatch.inertia_scale = x; }},
    {"thrust-coefficient-scale", "plant kF / model kF", false, false,
     [](SweepPoint& p, double x) { p.scenario.mismatch.thrust_coefficient_scale = x; }},
    {"moment-coefficient-scale", "plant kM / model kM", false, false,
     [](SweepPoint& p, double x) { p.scenario.mismatch.moment_coefficient_scale = x; }},
    {"motor-time-constant-scale", "scale of both motor time constants", false, true,
     [](SweepPoint& p, double x) { p.scenario.mismatch.motor_time_constant_scale = x; }},
    {"wind-x", "mean wind, world x (m/s)", false, true,
     [](SweepPoint& p, double x) { p.scenario.disturbances.wind.mean_m_s.x() = x; }},
    {"wind-y", "mean wind, world y (m/s)", false, true,
     [](SweepPoint& p, double x) { p.scenario.disturbances.wind.mean_m_s.y() = x; }},
    {"wind-z", "mean wind, world z (m/s)", false, true,
     [](SweepPoint& p, double x) { p.scenario.disturbances.wind.mean_m_s.z() = x; }},
    {"gust-intensity", "gust standard deviation per axis (m/s)", false, true,
     [](SweepPoint& p, double x) { p.scenario.disturbances.wind.gust_intensity_m_s = x; }},
    {"gust-time-constant", "gust correlation time (s)", false, true,
     [](SweepPoint& p, double x) { p.scenario.disturbances.wind.gust_time_constant_s = x; }},
    {"noise-position", "odometry noise, position (m)", false, false,
     [](SweepPoint& p, double x) { p.scenario.disturbances.noise.position_m = x; }},
    {"noise-velocity", "odometry noise, velocity (m/s)", false, false,
     [](SweepPoint& p, double x) { p.scenario.disturbances.noise.velocity_m_s = x; }},
    {"noise-attitude", "odometry noise, angles (rad)", false, false,
     [](SweepPoint& p, double x) { p.scenario.disturbances.noise.attitude_rad = x; }},
    {"noise-rate", "odometry noise, angle rates (rad/s)", false, false,
     [](SweepPoint& p, double x) { p.scenario.disturbances.noise.rate_rad_s = x; }},
    {"control-delay", "command delay (control periods)", true, false,
     [](SweepPoint& p, double x) {
       p.scenario.disturbances.control_delay_steps = static_cast<int>(x);
     }},
    {"control-rate", "controller rate (Hz)", false, false,
     [](SweepPoint& p, double x) { p.options.control_rate_hz = x; }},
    {"plant-step", "RK4 step (s)", false, false,
     [](SweepPoint& p, double x) { p.options.plant_step_s = x; }},
    {"hold", "flight time after the last waypoint (s)", false, false,
     [](SweepPoint& p, double x) { p.options.hold_s = x; }},
    {"time-scale", "every waypoint time multiplied by this", false, false,
     [](SweepPoint& p, double x) { p.time_scale = x; }},
  };
  // clang-format on
  const std::vector<SweepVariable> extra = extra_gain_variables();
  v.insert(v.end(), extra.begin(), extra.end());
  v.insert(v.end(), flight.begin(), flight.end());
  return v;
}

[[noreturn]] void fail(const std::string& spec, const std::string& why,
                       const char* option = "vary") {
  throw UsageError(fmt::format("option '{}' = '{}': {}", option, spec, why));
}

// Every name an axis may take, for suggestions.
po::options_description known_names() {
  po::options_description d;
  for (const SweepVariable& v : sweep_variables()) d.add_options()(v.name, v.what.c_str());
  d.add_options()("gains", "gain sets")("plant", "plants")("trajectory", "trajectories");
  return d;
}

double parse_number(const std::string& spec, const std::string& text) {
  double value = 0.0;
  const char* begin = text.data();
  const char* end = begin + text.size();
  if (!text.empty() && *begin == '+') ++begin;
  const auto [ptr, ec] = std::from_chars(begin, end, value);
  if (text.empty() || ec != std::errc() || ptr != end) {
    fail(spec, fmt::format("'{}' is not a number", text));
  }
  if (!std::isfinite(value)) fail(spec, fmt::format("'{}' is not finite", text));
  return value;
}

std::size_t parse_count(const std::string& spec, const std::string& text) {
  long long n = 0;
  const auto [ptr, ec] = std::from_chars(text.data(), text.data() + text.size(), n);
  if (text.empty() || ec != std::errc() || ptr != text.data() + text.size()) {
    fail(spec, fmt::format("n = '{}' must be a whole number of points", text));
  }
  if (n < 1) fail(spec, fmt::format("n = {}: must be at least 1", n));
  if (n > static_cast<long long>(kMaxAxisValues)) {
    fail(spec, fmt::format("n = {}: at most {} points per axis", n, kMaxAxisValues));
  }
  return static_cast<std::size_t>(n);
}

// Rounds a computed grid value to 12 significant digits, so that 0:1:11 gives 0.3 and not
// 0.30000000000000004: the CSV shows what was flown, and what was flown reads well.
double snap(double v) {
  const std::string text = fmt::format("{:.12g}", v);
  double snapped = v;
  std::from_chars(text.data(), text.data() + text.size(), snapped);
  return snapped;
}

std::vector<double> range_values(const std::string& spec, const std::vector<std::string>& parts,
                                 bool log) {
  const double lo = parse_number(spec, parts[0]);
  const double hi = parse_number(spec, parts[1]);
  const std::size_t n = parse_count(spec, parts[2]);
  if (lo > hi) fail(spec, fmt::format("lo = {} is above hi = {}", lo, hi));
  if (n == 1 && lo != hi) {
    fail(spec, fmt::format("n = 1 with lo < hi; write NAME={} for one value, or n >= 2", lo));
  }
  if (n > 1 && lo == hi)
    fail(spec, fmt::format("lo = hi = {} with n = {}: repeats one value", lo, n));
  if (log && lo <= 0.0) {
    fail(spec, fmt::format("--log needs lo > 0 (lo = {}); geometric spacing has no zero", lo));
  }
  std::vector<double> values(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double t = n == 1 ? 0.0 : static_cast<double>(i) / static_cast<double>(n - 1);
    values[i] = snap(log ? lo * std::pow(hi / lo, t) : lo + (hi - lo) * t);
  }
  values.front() = lo;  // The ends exactly as written.
  values.back() = hi;
  return values;
}

void parse_gain_sets(const std::string& spec, const std::string& text, SweepAxis& axis,
                     const char* option = "vary") {
  const std::vector<NamedGains> sets = public_gain_sets();
  for (const std::string& entry : split_trimmed(text, ',')) {
    if (entry.empty()) fail(spec, "an empty gain set; separate sets by single commas", option);
    const auto named = std::find_if(sets.begin(), sets.end(),
                                    [&](const NamedGains& s) { return s.name == entry; });
    if (named != sets.end()) {
      axis.labels.push_back(named->name);
      axis.gain_sets.push_back(named->gains);
      continue;
    }
    const std::size_t equals = entry.find('=');
    const std::string label = equals == std::string::npos ? entry : trim(entry.substr(0, equals));
    const std::string path = equals == std::string::npos ? entry : trim(entry.substr(equals + 1));
    if (label.empty() || path.empty())
      fail(spec, fmt::format("'{}': write LABEL=FILE", entry), option);
    try {
      axis.gain_sets.push_back(read_gains_file(path));
      validate(axis.gain_sets.back());
    } catch (const std::exception& e) {
      std::string names;
      for (const NamedGains& s : sets) names += (names.empty() ? "" : ", ") + s.name;
      fail(spec,
           fmt::format("'{}' is neither a public set ({}) nor a usable gains file: {}", entry,
                       names, e.what()),
           option);
    }
    axis.labels.push_back(label);
  }
}

void parse_plants(const std::string& spec, const std::string& text, SweepAxis& axis) {
  const std::vector<std::string>& presets = plant_preset_names();
  for (const std::string& entry : split_trimmed(text, ',')) {
    const std::size_t equals = entry.find('=');
    const std::string label = equals == std::string::npos ? entry : trim(entry.substr(0, equals));
    const std::string what = equals == std::string::npos ? entry : trim(entry.substr(equals + 1));
    if (label.empty() || what.empty()) fail(spec, fmt::format("'{}': write LABEL=FILE", entry));
    if (std::find(presets.begin(), presets.end(), what) != presets.end()) {
      axis.plants.push_back(plant_preset(what));
    } else if (what.find_first_of("/.") == std::string::npos) {
      fail(spec, fmt::format("plant '{}' is not a preset ({}) nor a plant file (a path)", what,
                             fmt::join(presets, ", ")));
    } else {
      try {
        axis.plants.push_back(read_plant_file(what));
      } catch (const std::exception& e) {
        fail(spec, fmt::format("plant '{}' is not a preset ({}) nor a usable plant file: {}", what,
                               fmt::join(presets, ", "), e.what()));
      }
    }
    axis.labels.push_back(label);
  }
}

// "handout,step:dx=1,fast=handout:time-scale=0.5": an item is LABEL=SPEC where an '=' comes
// before any ':' (a spec's own '=' follow its name's ':').
void parse_trajectories(const std::string& spec, const std::string& text, SweepAxis& axis) {
  for (const std::string& entry : split_trimmed(text, ',')) {
    const std::size_t equals = entry.find('=');
    const bool labelled = equals != std::string::npos && equals < entry.find(':');
    const std::string label = labelled ? trim(entry.substr(0, equals)) : entry;
    const std::string what = labelled ? trim(entry.substr(equals + 1)) : entry;
    if (label.empty() || what.empty()) {
      fail(spec, fmt::format("'{}': write SPEC or LABEL=SPEC", entry));
    }
    try {
      axis.trajectories.push_back(trajectory_from_spec(what));
      const std::string problem = waypoint_limits_problem(axis.trajectories.back().waypoints());
      if (!problem.empty()) throw std::invalid_argument(problem);
    } catch (const std::invalid_argument& e) {
      fail(spec, fmt::format("trajectory '{}': {}", what, e.what()));
    }
    axis.labels.push_back(label);
  }
}

}  // namespace

const std::vector<SweepVariable>& sweep_variables() {
  static const std::vector<SweepVariable> kVariables = make_variables();
  return kVariables;
}

const SweepVariable* find_sweep_variable(const std::string& name) {
  for (const SweepVariable& v : sweep_variables()) {
    if (name == v.name) return &v;
  }
  return nullptr;
}

void SweepAxis::apply(std::size_t i, SweepPoint& point) const {
  switch (kind) {
    case Kind::kNumber:
      for (const SweepVariable* v : variables) v->set(point, values[i]);
      break;
    case Kind::kGains:
      point.gains = gain_sets[i];
      break;
    case Kind::kPlant:
      point.scenario.plant = plants[i].dynamics;
      point.plant = &plants[i];
      break;
    case Kind::kTrajectory:
      point.trajectory = &trajectories[i];
      break;
  }
}

SweepAxis parse_gain_set_list(const std::string& text, const char* option) {
  SweepAxis axis;
  axis.kind = SweepAxis::Kind::kGains;
  parse_gain_sets(text, text, axis, option);
  return axis;
}

SweepAxis parse_axis(const std::string& spec, bool log) {
  SweepAxis axis;
  axis.spec = spec;
  axis.log = log;
  const std::size_t equals = spec.find('=');
  if (equals == std::string::npos) {
    fail(spec, "expected NAME=lo:hi:n, NAME=v1,v2,... or NAME=v");
  }
  axis.column = trim(spec.substr(0, equals));
  const std::string values = trim(spec.substr(equals + 1));
  if (values.empty()) fail(spec, "no values after '='");

  if (axis.column == "gains" || axis.column == "plant" || axis.column == "trajectory") {
    if (log) fail(spec, fmt::format("--log does not apply to the {} axis", axis.column));
    if (axis.column == "gains") {
      axis.kind = SweepAxis::Kind::kGains;
      parse_gain_sets(spec, values, axis);
    } else if (axis.column == "plant") {
      axis.kind = SweepAxis::Kind::kPlant;
      parse_plants(spec, values, axis);
    } else {
      axis.kind = SweepAxis::Kind::kTrajectory;
      parse_trajectories(spec, values, axis);
    }
  } else {
    const po::options_description names = known_names();
    for (const std::string& name : split_trimmed(axis.column, '+')) {
      const SweepVariable* v = find_sweep_variable(name);
      if (v == nullptr) {
        const std::string nearest = nearest_option(name, names);
        std::string why = name.empty() ? std::string("empty variable name")
                                       : fmt::format("unknown variable '{}'", name);
        if (name == "gains" || name == "plant" || name == "trajectory") {
          why = fmt::format("'{}' cannot be tied", name);
        }
        if (!nearest.empty() && nearest != name)
          why += fmt::format(" (did you mean '{}'?)", nearest);
        fail(spec, why);
      }
      if (std::find(axis.variables.begin(), axis.variables.end(), v) != axis.variables.end()) {
        fail(spec, fmt::format("'{}' named twice", name));
      }
      axis.variables.push_back(v);
    }
    const std::vector<std::string> range = split_trimmed(values, ':');
    if (range.size() == 3) {
      axis.values = range_values(spec, range, log);
    } else if (range.size() == 1) {
      if (log) fail(spec, "--log applies to a lo:hi:n range, not to a list of values");
      for (const std::string& item : split_trimmed(values, ',')) {
        axis.values.push_back(parse_number(spec, item));
      }
      if (axis.values.size() > kMaxAxisValues) {
        fail(spec,
             fmt::format("{} values: at most {} per axis", axis.values.size(), kMaxAxisValues));
      }
    } else {
      fail(spec, "a range is lo:hi:n, three fields");
    }
    for (const SweepVariable* v : axis.variables) {
      if (!v->whole) continue;
      for (const double x : axis.values) {
        if (x != std::round(x) || std::abs(x) > 1e9) {
          fail(spec, fmt::format("{} takes whole numbers; the axis gives {}", v->name, x));
        }
      }
    }
    for (const double x : axis.values) axis.labels.push_back(fmt::format("{}", x));
  }
  return axis;
}

SweepGrid::SweepGrid(const std::vector<std::string>& vary, const std::vector<std::string>& logs) {
  if (vary.empty()) {
    throw UsageError("option 'vary' is required: give at least one --vary NAME=lo:hi:n");
  }
  // Which spec each --log name applies to.
  std::vector<bool> log(vary.size(), false);
  for (const std::string& name : logs) {
    bool found = false;
    for (std::size_t a = 0; a < vary.size(); ++a) {
      const std::string column = trim(vary[a].substr(0, vary[a].find('=')));
      const std::vector<std::string> names = split_trimmed(column, '+');
      if (column == name || std::find(names.begin(), names.end(), name) != names.end()) {
        log[a] = true;
        found = true;
      }
    }
    if (!found) {
      throw UsageError(fmt::format("option 'log' = '{}': no --vary axis varies '{}'", name, name));
    }
  }
  for (std::size_t a = 0; a < vary.size(); ++a) {
    SweepAxis axis = parse_axis(vary[a], log[a]);
    for (const SweepAxis& other : axes_) {
      const bool same_category = axis.kind != SweepAxis::Kind::kNumber && axis.kind == other.kind;
      bool shared = same_category;
      for (const SweepVariable* v : axis.variables) {
        shared = shared || std::find(other.variables.begin(), other.variables.end(), v) !=
                               other.variables.end();
      }
      if (shared) {
        throw UsageError(fmt::format("option 'vary' = '{}': '{}' is already varied by '{}'",
                                     axis.spec, axis.column, other.spec));
      }
    }
    axes_.push_back(std::move(axis));
  }
}

std::size_t SweepGrid::size() const {
  std::size_t n = 1;
  for (const SweepAxis& a : axes_) {
    if (a.size() != 0 && n > std::numeric_limits<std::size_t>::max() / a.size()) {
      return std::numeric_limits<std::size_t>::max();
    }
    n *= a.size();
  }
  return n;
}

std::vector<std::size_t> SweepGrid::coordinates(std::size_t index) const {
  std::vector<std::size_t> c(axes_.size());
  for (std::size_t a = axes_.size(); a-- > 0;) {
    c[a] = index % axes_[a].size();
    index /= axes_[a].size();
  }
  return c;
}

SweepPoint SweepGrid::point(std::size_t index, const SweepPoint& base) const {
  SweepPoint p = base;
  const std::vector<std::size_t> c = coordinates(index);
  // Whole gain sets first, so that an axis on one gain refines the set.
  for (std::size_t a = 0; a < axes_.size(); ++a) {
    if (axes_[a].kind == SweepAxis::Kind::kGains) axes_[a].apply(c[a], p);
  }
  for (std::size_t a = 0; a < axes_.size(); ++a) {
    if (axes_[a].kind != SweepAxis::Kind::kGains) axes_[a].apply(c[a], p);
  }
  return p;
}

bool SweepGrid::varies_gains() const {
  return std::any_of(axes_.begin(), axes_.end(),
                     [](const SweepAxis& a) { return a.kind == SweepAxis::Kind::kGains; });
}

std::optional<ControllerKind> SweepGrid::varied_controller() const {
  for (const SweepAxis& a : axes_) {
    for (const SweepVariable* v : a.variables) {
      if (v->extra_gain != nullptr) return v->controller;
    }
  }
  return std::nullopt;
}

bool SweepGrid::varies(const std::string& variable) const {
  for (const SweepAxis& a : axes_) {
    if (a.column == variable) return true;
    for (const SweepVariable* v : a.variables) {
      if (variable == v->name) return true;
    }
  }
  return false;
}

}  // namespace quadtune
