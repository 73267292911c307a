#include "tuner/identify/identification.h"

#include <algorithm>
#include <cmath>
#include <exception>
#include <limits>
#include <memory>
#include <mutex>
#include <stdexcept>

#include <Eigen/Eigenvalues>
#include <ceres/ceres.h>
#include <fmt/format.h>
#include <glog/logging.h>

#include "core/value_checks.h"
#include "tuner/identify/marginal_information.h"
#include "tuner/identify/shooting_window.h"

namespace quadtune {

using namespace identify;

namespace {

struct ParameterInfo {
  PlantParameter parameter;
  const char* key;
  double* (*field)(PlantParams&);
  double unit_scale;  // The fit's step scale where the start value is 0.
};

const std::array<ParameterInfo, kParameterCount>& parameter_table() {
  static const std::array<ParameterInfo, kParameterCount> table = {{
      {kMass, "mass", [](PlantParams& p) { return &p.vehicle.mass_kg; }, 0.03},
      {kInertiaXx, "inertia-xx", [](PlantParams& p) { return &p.vehicle.inertia_xx_kg_m2; }, 1e-5},
      {kInertiaYy, "inertia-yy", [](PlantParams& p) { return &p.vehicle.inertia_yy_kg_m2; }, 1e-5},
      {kInertiaZz, "inertia-zz", [](PlantParams& p) { return &p.vehicle.inertia_zz_kg_m2; }, 1e-5},
      {kArmLength, "arm-length", [](PlantParams& p) { return &p.vehicle.arm_length_m; }, 0.05},
      {kRotorInertia, "rotor-inertia",
       [](PlantParams& p) { return &p.vehicle.rotor_inertia_kg_m2; }, 1e-7},
      {kThrustCoefficient, "thrust-coefficient",
       [](PlantParams& p) { return &p.vehicle.thrust_coefficient; }, 1e-8},
      {kMomentCoefficient, "moment-coefficient",
       [](PlantParams& p) { return &p.vehicle.moment_coefficient_m; }, 0.01},
      {kMotorTimeConstantUp, "motor-time-constant-up",
       [](PlantParams& p) { return &p.crazys.motor_time_constant_up_s; }, 0.02},
      {kMotorTimeConstantDown, "motor-time-constant-down",
       [](PlantParams& p) { return &p.crazys.motor_time_constant_down_s; }, 0.02},
      {kRotorDragCoefficient, "rotor-drag-coefficient",
       [](PlantParams& p) { return &p.crazys.rotor_drag_coefficient; }, 1e-5},
      {kRollingMomentCoefficient, "rolling-moment-coefficient",
       [](PlantParams& p) { return &p.crazys.rolling_moment_coefficient; }, 1e-6},
      {kInflowDragCoefficient, "inflow-drag-coefficient",
       [](PlantParams& p) { return &p.crazys.inflow_drag_coefficient; }, 1e-6},
      {kRotorHeight, "rotor-height", [](PlantParams& p) { return &p.crazys.rotor_height_m; }, 0.01},
  }};
  return table;
}

double value_of(PlantParams p, PlantParameter k) { return *parameter_table()[k].field(p); }

// The fit moves theta; parameter k is start_k + theta_k scale_k, so theta is about 1 for a
// change of the parameter's own size and the problem is well scaled.
struct ParameterScaling {
  std::array<double, kParameterCount> start{}, scale{};

  explicit ParameterScaling(const PlantParams& p) {
    for (const ParameterInfo& info : parameter_table()) {
      start[info.parameter] = value_of(p, info.parameter);
      scale[info.parameter] =
          start[info.parameter] != 0.0 ? std::abs(start[info.parameter]) : info.unit_scale;
    }
  }
  template <typename T>
  Params<T> physical(const T* theta) const {
    Params<T> out;
    for (int k = 0; k < kParameterCount; ++k) out[k] = T(start[k]) + theta[k] * scale[k];
    return out;
  }
};

void check_options(const IdentifyOptions& o) {
  if (o.fit.empty()) throw std::invalid_argument("fit: name at least one parameter");
  for (auto p = o.fit.begin(); p != o.fit.end(); ++p) {
    if (std::find(o.fit.begin(), p, *p) != p) {
      throw std::invalid_argument(fmt::format("fit: {} is named twice", parameter_table()[*p].key));
    }
  }
  if (o.horizon < 1) throw std::invalid_argument("horizon must be at least 1 sample");
  if (o.stride < 0) throw std::invalid_argument("stride must be at least 0");
  const auto positive = require_positive;
  positive(o.max_step_s, "max-step");
  positive(o.sigma_position_m, "sigma-position");
  positive(o.sigma_velocity_m_s, "sigma-velocity");
  positive(o.sigma_attitude_rad, "sigma-attitude");
  positive(o.sigma_rate_rad_s, "sigma-rate");
  positive(o.sigma_rotor_speed_rad_s, "sigma-rotor-speed");
  positive(o.loss_scale, "loss-scale");
  positive(o.max_memory_mb, "max-memory");
}

std::string joined_keys(const std::vector<int>& parameters, const std::vector<int>& free) {
  std::string out;
  for (std::size_t i = 0; i < parameters.size(); ++i) {
    out += (i == 0 ? "" : i + 1 == parameters.size() ? " and " : ", ");
    out += parameter_table()[free[parameters[i]]].key;
  }
  return out;
}

std::vector<Measurement> measurements_of(const FlightRecord& record) {
  std::vector<Measurement> out;
  out.reserve(record.samples.size());
  for (const FlightSample& s : record.samples) {
    out.push_back({s.time_s, s.position_m, s.velocity_m_s, quaternion_of(s.euler_rad),
                   body_rates_of(s.euler_rad, s.euler_rate_rad_s), s.rotor_speed_rad_s,
                   s.rotor_command_rad_s});
  }
  return out;
}

struct WindowPlan {
  std::vector<WindowSpan> spans;
  int on_ground = 0;
  int without_history = 0;
};

// Windows of `horizon` intervals, `stride` samples apart; those that touch the ground are left
// out (the prediction has no ground contact), and those without `warmup_s` of commands before
// them when the rotor speed at their start comes from the commands' history.
WindowPlan plan_windows(const std::vector<Measurement>& samples, const IdentifyOptions& o,
                        double warmup_s) {
  WindowPlan plan;
  const int n = static_cast<int>(samples.size());
  double lowest = std::numeric_limits<double>::infinity();
  for (const Measurement& m : samples) lowest = std::min(lowest, m.position_m.z());
  const int stride = o.stride > 0 ? o.stride : o.horizon + 1;
  int warmup_first = 0;
  for (int first = 0; first + o.horizon < n; first += stride) {
    const WindowSpan w{0, first, first + o.horizon};
    bool airborne = true;
    for (int j = w.first; j <= w.last; ++j) {
      airborne = airborne && samples[j].position_m.z() > lowest + o.min_height_m;
    }
    if (!airborne) {
      ++plan.on_ground;
      continue;
    }
    if (warmup_s > 0.0) {
      if (samples[first].time_s - samples[0].time_s < warmup_s) {
        ++plan.without_history;
        continue;
      }
      while (samples[first].time_s - samples[warmup_first + 1].time_s >= warmup_s) ++warmup_first;
    }
    plan.spans.push_back({warmup_s > 0.0 ? warmup_first : first, w.first, w.last});
  }
  return plan;
}

// The memory a fit needs (MB), an upper estimate: the Jacobians of the residuals (Ceres' own and
// the one evaluated for the report) take about 26 bytes per residual and column, the rest some
// 50 MB (measured on records of 130 to 940 windows, with horizons of 20 and 40).
double estimated_memory_mb(const std::vector<WindowSpan>& spans, int node_size, int free) {
  double residuals = 0.0;
  for (const WindowSpan& w : spans) residuals += (w.last - w.first + 1) * node_size;
  return 64.0 + 32.0 * residuals * (free + node_size) / (1 << 20);
}

// Ceres logs through Google logging on stderr what the report says already (a residual block it
// could not evaluate, with its values: hundreds of lines on a record the plant cannot fly). While
// a fit runs only fatal messages pass; counted, so that fits on several threads restore the level
// when the last one ends.
class QuietCeres {
 public:
  QuietCeres() {
    const std::lock_guard<std::mutex> lock(mutex());
    if (fits()++ == 0) {
      saved() = FLAGS_minloglevel;
      FLAGS_minloglevel = google::GLOG_FATAL;
    }
  }
  ~QuietCeres() {
    const std::lock_guard<std::mutex> lock(mutex());
    if (--fits() == 0) FLAGS_minloglevel = saved();
  }
  QuietCeres(const QuietCeres&) = delete;
  QuietCeres& operator=(const QuietCeres&) = delete;

 private:
  static std::mutex& mutex() {
    static std::mutex m;
    return m;
  }
  static int& fits() {
    static int n = 0;
    return n;
  }
  static int& saved() {
    static int level = 0;
    return level;
  }
};

// A robust loss whose quadratic part holds a block of `residuals` whose RMS is below
// `loss_scale` noise levels.
ceres::LossFunction* loss_for(const IdentifyOptions& o, int residuals) {
  const double a = o.loss_scale * std::sqrt(static_cast<double>(residuals));
  if (o.loss == IdentifyLoss::kHuber) return new ceres::HuberLoss(a);
  if (o.loss == IdentifyLoss::kCauchy) return new ceres::CauchyLoss(a);
  return nullptr;
}

// Adds each window's node (started at the record), its prior and its prediction.
template <int kNode>
void add_windows(ceres::Problem& problem, const WindowContext& context,
                 const std::vector<WindowSpan>& spans, const ParameterScaling& scaling,
                 const IdentifyOptions& o, double* theta, std::vector<double>& nodes) {
  nodes.assign(spans.size() * kNode, 0.0);
  for (std::size_t k = 0; k < spans.size(); ++k) {
    double* node = nodes.data() + k * kNode;
    const Measurement& m = (*context.samples)[spans[k].first];
    for (int i = 0; i < 3; ++i) {
      node[i] = m.position_m[i];
      node[3 + i] = m.velocity_m_s[i];
      node[9 + i] = m.body_rate_rad_s[i];
    }
    for (int i = 12; i < kNode; ++i) node[i] = m.rotor_speed_rad_s[i - 12];
    problem.AddResidualBlock(new ceres::AutoDiffCostFunction<NodePrior<kNode>, kNode, kNode>(
                                 new NodePrior<kNode>(context, spans[k].first)),
                             loss_for(o, kNode), node);
    using Window = ShootingWindow<kNode, ParameterScaling>;
    auto* window = new Window(context, spans[k], scaling);
    const int residuals = window->residual_count();
    problem.AddResidualBlock(
        new ceres::AutoDiffCostFunction<Window, ceres::DYNAMIC, kParameterCount, kNode>(window,
                                                                                        residuals),
        loss_for(o, residuals), theta, node);
  }
}

// Converged when an iteration changes the cost by less than this share of it (see solve()).
constexpr double kFunctionTolerance = 1e-7;

// Reports each iteration of solve number `solve` to options.progress. Nothing it throws crosses
// Ceres: the solve is aborted and rethrow() throws it once Ceres has returned.
class ProgressCallback : public ceres::IterationCallback {
 public:
  ProgressCallback(const IdentifyOptions& options, int solve) : options_(options), solve_(solve) {}
  ceres::CallbackReturnType operator()(const ceres::IterationSummary& s) override {
    const double before = s.cost + std::max(0.0, s.cost_change);
    try {
      options_.progress({solve_, s.iteration, options_.max_iterations, s.cost,
                         before > 0.0 ? std::max(0.0, s.cost_change) / before : 0.0,
                         kFunctionTolerance});
    } catch (...) {
      thrown_ = std::current_exception();
      return ceres::SOLVER_ABORT;
    }
    return ceres::SOLVER_CONTINUE;
  }
  void rethrow() const {
    if (thrown_) std::rethrow_exception(thrown_);
  }

 private:
  const IdentifyOptions& options_;
  int solve_;
  std::exception_ptr thrown_;
};

ceres::Solver::Summary solve(ceres::Problem& problem, double* theta, std::vector<double>& nodes,
                             int node_size, const IdentifyOptions& options, int number) {
  const int max_iterations = options.max_iterations;
  ProgressCallback progress(options, number);
  ceres::Solver::Options solver;
  if (options.progress) solver.callbacks.push_back(&progress);
  // The nodes are independent of one another (no residual holds two), so the Schur complement
  // eliminates them window by window and leaves a system as small as the parameters: the cost
  // of an iteration grows with the flight's length, not with its cube.
  solver.linear_solver_type = ceres::DENSE_SCHUR;
  auto ordering = std::make_shared<ceres::ParameterBlockOrdering>();
  for (std::size_t k = 0; k < nodes.size(); k += node_size) {
    ordering->AddElementToGroup(nodes.data() + k, 0);
  }
  ordering->AddElementToGroup(theta, 1);
  solver.linear_solver_ordering = ordering;
  solver.max_num_iterations = max_iterations;
  // Converged when an iteration changes the cost by less than 1e-7 of it: at the cost of a noisy
  // flight (about half its residual count, 2e4 on a 10 s flight at every third window) that
  // moves the estimate by well under a tenth of its standard deviation (sqrt(2 dcost) sigma),
  // and a noise-free flight's cost falls by orders of magnitude per iteration to its end.
  solver.function_tolerance = kFunctionTolerance;
  solver.gradient_tolerance = 1e-12;
  // Relative to the whole vector, nodes included (rotor speeds of some 2000 rad/s): a step of
  // 1e-8 of it still moves the parameters, so this test is kept out of the way.
  solver.parameter_tolerance = 1e-14;
  solver.num_threads = 1;  // Bit-identical results.
  solver.logging_type = ceres::SILENT;
  ceres::Solver::Summary summary;
  ceres::Solve(solver, &problem, &summary);
  progress.rethrow();
  return summary;
}

// The weighted residuals without the loss, and their Jacobian (columns: the free parameters,
// then the nodes in order) when `jacobian` is given.
std::vector<double> evaluate(ceres::Problem& problem, double* theta, std::vector<double>& nodes,
                             int node_size, ceres::CRSMatrix* jacobian) {
  ceres::Problem::EvaluateOptions evaluate;
  evaluate.apply_loss_function = false;
  evaluate.parameter_blocks.push_back(theta);
  for (std::size_t k = 0; k < nodes.size(); k += node_size) {
    evaluate.parameter_blocks.push_back(nodes.data() + k);
  }
  double cost = 0.0;
  std::vector<double> residuals;
  problem.Evaluate(evaluate, &cost, &residuals, nullptr, jacobian);
  return residuals;
}

// The rotation from attitude q_WB `from` to `to` in `from`'s body axes, 2 vec(from^-1 to) (small
// angles), as the attitude residual measures it.
Eigen::Vector3d small_rotation(const Eigen::Vector4d& from, const Eigen::Vector4d& to) {
  const double w = from[0] * to[0] + from[1] * to[1] + from[2] * to[2] + from[3] * to[3];
  const Eigen::Vector3d v(from[0] * to[1] - from[1] * to[0] - from[2] * to[3] + from[3] * to[2],
                          from[0] * to[2] + from[1] * to[3] - from[2] * to[0] - from[3] * to[1],
                          from[0] * to[3] - from[1] * to[2] + from[2] * to[1] - from[3] * to[0]);
  return (w < 0.0 ? -2.0 : 2.0) * v;
}

// IdentifyReport::record_noise_levels before the floor. For white noise of level s a sample's
// departure from a (1 - b) previous + b next has the RMS s sqrt(1 + (1 - b)^2 + b^2), which it is
// divided by; the median of |N(0, 1)| is 0.6745.
NoiseLevels record_noise_levels(const std::vector<Measurement>& samples,
                                const std::vector<WindowSpan>& spans, int node_size) {
  std::array<std::vector<double>, 16> departures;
  for (const WindowSpan& w : spans) {
    for (int j = w.first + 1; j < w.last; ++j) {
      const Measurement &p = samples[j - 1], &m = samples[j], &n = samples[j + 1];
      const double b = (m.time_s - p.time_s) / (n.time_s - p.time_s), a = 1.0 - b;
      const double norm = std::sqrt(1.0 + a * a + b * b);
      auto add = [&](int channel, double previous, double here, double next) {
        departures[channel].push_back(std::abs(here - (a * previous + b * next)) / norm);
      };
      const Eigen::Vector3d turned = small_rotation(p.attitude, m.attitude),
                            turned_next = small_rotation(p.attitude, n.attitude);
      for (int i = 0; i < 3; ++i) {
        add(i, p.position_m[i], m.position_m[i], n.position_m[i]);
        add(3 + i, p.velocity_m_s[i], m.velocity_m_s[i], n.velocity_m_s[i]);
        add(6 + i, 0.0, turned[i], turned_next[i]);
        add(9 + i, p.body_rate_rad_s[i], m.body_rate_rad_s[i], n.body_rate_rad_s[i]);
      }
      for (int i = 12; i < node_size; ++i) {
        add(i, p.rotor_speed_rad_s[i - 12], m.rotor_speed_rad_s[i - 12],
            n.rotor_speed_rad_s[i - 12]);
      }
    }
  }
  std::array<double, 5> sum{}, count{};
  for (int channel = 0; channel < node_size; ++channel) {
    std::vector<double>& d = departures[channel];
    if (d.empty()) continue;
    const auto middle = d.begin() + static_cast<std::ptrdiff_t>(d.size() / 2);
    std::nth_element(d.begin(), middle, d.end());
    const double level = *middle / 0.6744897501960817;
    sum[group_of_channel(channel)] += level * level;
    ++count[group_of_channel(channel)];
  }
  NoiseLevels out;
  for (int g = 0; g < 5; ++g) {
    out[g] = count[g] > 0 ? std::sqrt(sum[g] / count[g]) : std::numeric_limits<double>::quiet_NaN();
  }
  return out;
}

// Per channel group, sum r^2 and count over the residuals (each block a multiple of the node's
// layout, so that a residual's channel is its index modulo the node size).
struct ChannelSums {
  std::array<double, 16> sum{};
  std::array<long, 16> count{};
};
ChannelSums channel_sums(const std::vector<double>& residuals, int node_size) {
  ChannelSums out;
  for (std::size_t r = 0; r < residuals.size(); ++r) {
    out.sum[r % node_size] += residuals[r] * residuals[r];
    ++out.count[r % node_size];
  }
  return out;
}

// Per window, the RMS of its prediction's residuals by channel group in physical units (each
// residual times its group's noise level; NaN for a group without residuals). `residuals` as
// evaluate() returns them: the blocks in the order add_windows added them, per window its
// prior (node_size residuals) and then its prediction.
std::vector<std::array<double, 5>> window_group_rms(const std::vector<double>& residuals,
                                                    const std::vector<WindowSpan>& spans,
                                                    int node_size, const NoiseLevels& noise) {
  std::vector<std::array<double, 5>> out;
  out.reserve(spans.size());
  std::size_t at = 0;
  for (const WindowSpan& w : spans) {
    at += static_cast<std::size_t>(node_size);  // The prior.
    const std::size_t n = static_cast<std::size_t>(w.last - w.first) * node_size;
    std::array<double, 5> sum{}, count{};
    for (std::size_t r = 0; r < n; ++r) {
      const int g = group_of_channel(static_cast<int>(r % node_size));
      const double e = residuals[at + r] * noise[g];
      sum[g] += e * e;
      ++count[g];
    }
    at += n;
    std::array<double, 5> rms;
    for (int g = 0; g < 5; ++g) {
      rms[g] =
          count[g] > 0 ? std::sqrt(sum[g] / count[g]) : std::numeric_limits<double>::quiet_NaN();
    }
    out.push_back(rms);
  }
  if (at != residuals.size()) {
    throw std::logic_error(
        fmt::format("window_group_rms: {} residuals for windows of {}", residuals.size(), at));
  }
  return out;
}

}  // namespace

const char* parameter_key(PlantParameter p) { return parameter_table()[p].key; }

std::vector<std::string> physical_range_problems(const PlantParams& p,
                                                 const std::vector<PlantParameter>& fit) {
  auto fitted = [&](std::initializer_list<PlantParameter> any) {
    return std::any_of(any.begin(), any.end(), [&](PlantParameter k) {
      return std::find(fit.begin(), fit.end(), k) != fit.end();
    });
  };
  std::vector<std::string> out;
  const VehicleParams& v = p.vehicle;
  const std::array<double, 3> inertia = {v.inertia_xx_kg_m2, v.inertia_yy_kg_m2,
                                         v.inertia_zz_kg_m2};
  const std::array<PlantParameter, 3> axes = {kInertiaXx, kInertiaYy, kInertiaZz};
  if (fitted({kInertiaXx, kInertiaYy, kInertiaZz, kMass, kArmLength})) {
    const double largest = v.mass_kg * 4.0 * v.arm_length_m * v.arm_length_m;
    for (int i = 0; i < 3; ++i) {
      if (inertia[i] > largest) {
        out.push_back(fmt::format(
            "{} = {:.4g} kg m^2 is above mass x (2 arm-length)^2 = {:.4g}, all the mass at twice "
            "the arm's length from the axis",
            parameter_key(axes[i]), inertia[i], largest));
      }
    }
  }
  if (fitted({kMass, kThrustCoefficient})) {
    const double thrust_to_weight = 4.0 * v.thrust_coefficient * v.max_rotor_speed_rad_s *
                                    v.max_rotor_speed_rad_s / (v.mass_kg * p.crazys.gravity_m_s2);
    if (thrust_to_weight < 1.0) {
      out.push_back(fmt::format(
          "the thrust-to-weight ratio 4 thrust-coefficient max-rotor-speed^2 / (mass gravity) = "
          "{:.3g} is below 1: the vehicle could not have flown the record",
          thrust_to_weight));
    }
  }
  return out;
}

const std::array<const char*, IdentifyReport::kStates>& IdentifyReport::state_names() {
  static const std::array<const char*, kStates> names = {
      "x_m",     "y_m",     "z_m",     "vx_m_s",  "vy_m_s",   "vz_m_s",   "roll_rad", "pitch_rad",
      "yaw_rad", "p_rad_s", "q_rad_s", "r_rad_s", "w1_rad_s", "w2_rad_s", "w3_rad_s", "w4_rad_s"};
  return names;
}

std::vector<PlantParameter> parse_fit_list(const std::string& text) {
  std::vector<PlantParameter> out;
  auto add = [&](PlantParameter p) {
    if (std::find(out.begin(), out.end(), p) == out.end()) out.push_back(p);
  };
  std::string names;
  for (const ParameterInfo& info : parameter_table()) names += std::string(info.key) + ", ";
  const std::string allowed = fmt::format(
      "names are {}or the groups inertia, motor-time-constant, drag, rolling-moment", names);
  std::size_t begin = 0;
  while (begin <= text.size()) {
    const std::size_t end = std::min(text.find(',', begin), text.size());
    std::string name = text.substr(begin, end - begin);
    name.erase(0, name.find_first_not_of(" \t"));
    name.erase(name.find_last_not_of(" \t") + 1);
    begin = end + 1;
    if (name.empty()) continue;
    if (name == "inertia") {
      add(kInertiaXx);
      add(kInertiaYy);
      add(kInertiaZz);
    } else if (name == "motor-time-constant") {
      add(kMotorTimeConstantUp);
      add(kMotorTimeConstantDown);
    } else if (name == "drag") {
      add(kRotorDragCoefficient);
    } else if (name == "rolling-moment") {
      add(kRollingMomentCoefficient);
    } else {
      const auto& table = parameter_table();
      const auto it = std::find_if(table.begin(), table.end(),
                                   [&](const ParameterInfo& i) { return name == i.key; });
      if (it == table.end()) {
        throw std::invalid_argument(
            fmt::format("'{}' is not a fittable parameter: {}", name, allowed));
      }
      add(it->parameter);
    }
  }
  if (out.empty()) throw std::invalid_argument("no parameter named: " + allowed);
  std::sort(out.begin(), out.end());
  return out;
}

IdentifyReport identify_plant(const FlightRecord& record, const PlantParams& start,
                              const IdentifyOptions& options) {
  check_options(options);
  validate(start.vehicle);
  validate(start.crazys);
  if (!record.has_commands && !record.has_speeds) {
    throw std::invalid_argument(
        fmt::format("{} has neither rotor speeds nor rotor commands: nothing drives the rotors",
                    record.source));
  }
  const bool fits_motor = std::any_of(options.fit.begin(), options.fit.end(), [](auto p) {
    return p == kMotorTimeConstantUp || p == kMotorTimeConstantDown;
  });
  if (fits_motor && !record.has_commands) {
    throw std::invalid_argument(fmt::format(
        "{} has no rotor commands (w_cmd1..w_cmd4): the motor time constants cannot be fitted "
        "from rotor speeds alone; map the command columns with --columns or leave "
        "motor-time-constant out of --fit",
        record.source));
  }
  const RotorDrive drive = !record.has_commands ? RotorDrive::kRecordedSpeeds
                           : record.has_speeds  ? RotorDrive::kCommandsFromNodeSpeeds
                                                : RotorDrive::kCommandsFromHistory;
  const int node_size = node_size_of(drive);
  // Commands alone: the rotor speed at a window's start is the motor lag run over the commands
  // of the 30 start time constants before it, from the command there (its start value is then
  // forgotten to exp(-30); the fit's time constants stay within a few times the start's).
  const double warmup_s = drive == RotorDrive::kCommandsFromHistory
                              ? 30.0 * std::max(start.crazys.motor_time_constant_up_s,
                                                start.crazys.motor_time_constant_down_s)
                              : 0.0;

  const std::vector<Measurement> samples = measurements_of(record);
  const int n = static_cast<int>(samples.size());
  const WindowPlan plan = plan_windows(samples, options, warmup_s);
  const int free = static_cast<int>(options.fit.size());
  const int needed = std::max(10, 5 * free);
  if (static_cast<int>(plan.spans.size()) < needed) {
    const double duration = n > 1 ? samples.back().time_s - samples.front().time_s : 0.0;
    throw std::invalid_argument(fmt::format(
        "{} is too short to identify {} parameter(s): {} samples ({:.3g} s), {} window(s) of {} "
        "samples in the air (more than {} m above the lowest sample{}), at least {} needed; "
        "record a longer flight or shorten --horizon",
        record.source, free, n, duration, plan.spans.size(), options.horizon, options.min_height_m,
        warmup_s > 0.0 ? fmt::format(", after {:.3g} s of rotor commands", warmup_s) : "", needed));
  }

  const double memory_mb = estimated_memory_mb(plan.spans, node_size, free);
  if (memory_mb > options.max_memory_mb) {
    throw std::invalid_argument(fmt::format(
        "{}: a fit of its {} windows needs about {:.0f} MB, above the {:.0f} MB allowed "
        "(--max-memory); fit every k-th window with --stride k x {} (k > 1), or allow more",
        record.source, plan.spans.size(), memory_mb, options.max_memory_mb, options.horizon + 1));
  }

  const QuietCeres quiet;
  const ParameterScaling scaling(start);
  std::array<double, kParameterCount> theta{};
  const NoiseLevels assumed = {options.sigma_position_m, options.sigma_velocity_m_s,
                               options.sigma_attitude_rad, options.sigma_rate_rad_s,
                               options.sigma_rotor_speed_rad_s};
  NoiseLevels noise = assumed;
  const WindowContext context{&samples,
                              &noise,
                              drive,
                              start.crazys.gravity_m_s2,
                              start.vehicle.max_rotor_speed_rad_s,
                              options.max_step_s};
  ceres::Problem problem;
  std::vector<double> nodes;
  if (node_size == 16) {
    add_windows<16>(problem, context, plan.spans, scaling, options, theta.data(), nodes);
  } else {
    add_windows<12>(problem, context, plan.spans, scaling, options, theta.data(), nodes);
  }
  std::vector<int> constant;
  for (int k = 0; k < kParameterCount; ++k) {
    if (std::find(options.fit.begin(), options.fit.end(), k) == options.fit.end()) {
      constant.push_back(k);
    }
  }
  if (!constant.empty()) {
    problem.SetManifold(theta.data(), new ceres::SubsetManifold(kParameterCount, constant));
  }
  // Physical values stay positive (a tenth of the start at least) where the plant needs them so.
  for (PlantParameter k : options.fit) {
    if (k == kRotorHeight) continue;
    const double lower =
        k == kRotorDragCoefficient || k == kRollingMomentCoefficient || k == kInflowDragCoefficient
            ? -scaling.start[k] / scaling.scale[k]
            : -0.9 * scaling.start[k] / scaling.scale[k];
    problem.SetParameterLowerBound(theta.data(), k, lower);
  }

  // Two solves: the first with the assumed noise levels, the second with each channel group's
  // level measured from the first's residuals (a feasible generalised least squares), so that
  // the weights, and the covariance, hold for the record's noise rather than the assumed one.
  // The measured level is corrected for the unknowns' share of the residuals and kept above
  // 1 % of the assumed one (a noise-free channel would otherwise weigh without limit).
  // The start plant's predictions, from the record's own states, for the report.
  const std::vector<std::array<double, 5>> start_errors = window_group_rms(
      evaluate(problem, theta.data(), nodes, node_size, nullptr), plan.spans, node_size, noise);
  const ceres::Solver::Summary first = solve(problem, theta.data(), nodes, node_size, options, 1);
  {
    const std::vector<double> residuals =
        evaluate(problem, theta.data(), nodes, node_size, nullptr);
    const ChannelSums sums = channel_sums(residuals, node_size);
    const double rows = static_cast<double>(residuals.size());
    const double dof = rows / std::max(1.0, rows - free - static_cast<double>(nodes.size()));
    std::array<double, 5> sum{}, count{};
    for (int i = 0; i < node_size; ++i) {
      sum[group_of_channel(i)] += sums.sum[i];
      count[group_of_channel(i)] += static_cast<double>(sums.count[i]);
    }
    for (int g = 0; g < 5; ++g) {
      if (count[g] == 0.0) continue;
      noise[g] = std::max(0.01 * assumed[g], noise[g] * std::sqrt(sum[g] / count[g] * dof));
    }
  }
  const ceres::Solver::Summary summary = solve(problem, theta.data(), nodes, node_size, options, 2);

  IdentifyReport report;
  report.windows = static_cast<int>(plan.spans.size());
  report.samples = n;
  report.skipped_windows = plan.on_ground;
  report.windows_without_history = plan.without_history;
  report.node_size = node_size;
  report.used_commands = drive != RotorDrive::kRecordedSpeeds;
  report.used_speeds = record.has_speeds;
  report.noise_levels = noise;
  report.iterations = static_cast<int>(first.iterations.size() + summary.iterations.size()) - 2;
  report.initial_cost = first.initial_cost;
  report.final_cost = summary.final_cost;
  report.converged = summary.termination_type == ceres::CONVERGENCE;
  report.termination = fmt::format(
      "{}: {}", ceres::TerminationTypeToString(summary.termination_type), summary.message);

  ceres::CRSMatrix jacobian;
  const std::vector<double> residuals =
      evaluate(problem, theta.data(), nodes, node_size, &jacobian);
  {
    const ChannelSums sums = channel_sums(residuals, node_size);
    for (int i = 0; i < IdentifyReport::kStates; ++i) {
      report.residual_rms[i] = i < node_size
                                   ? std::sqrt(sums.sum[i] / static_cast<double>(sums.count[i])) *
                                         noise[group_of_channel(i)]
                                   : std::numeric_limits<double>::quiet_NaN();
    }
  }

  const std::vector<std::array<double, 5>> fitted_errors =
      window_group_rms(residuals, plan.spans, node_size, noise);
  for (std::size_t k = 0; k < plan.spans.size(); ++k) {
    report.window_errors.push_back(
        {samples[plan.spans[k].first].time_s, start_errors[k], fitted_errors[k]});
  }

  // Model mismatch: residuals far above the noise the record shows on its own, values outside
  // their physical range or pinned at the fit's bound.
  report.record_noise_levels = record_noise_levels(samples, plan.spans, node_size);
  for (int g = 0; g < 5; ++g) {
    report.record_noise_levels[g] = std::max(report.record_noise_levels[g], 0.01 * assumed[g]);
    double sum = 0.0;
    int count = 0;
    for (int i = 0; i < node_size; ++i) {
      if (group_of_channel(i) != g) continue;
      sum += report.residual_rms[i] * report.residual_rms[i];
      ++count;
    }
    report.residual_to_record_noise[g] =
        count > 0 ? std::sqrt(sum / count) / report.record_noise_levels[g]
                  : std::numeric_limits<double>::quiet_NaN();
    if (report.residual_to_record_noise[g] > IdentifyReport::kMismatchRatio) {
      constexpr const char* kGroups[] = {"position (m)", "velocity (m/s)", "attitude (rad)",
                                         "body rate (rad/s)", "rotor speed (rad/s)"};
      report.mismatch.push_back(fmt::format(
          "the {} residuals, RMS {:.3g}, are {:.3g} times the noise the record shows ({:.3g}): "
          "the plant does not explain the record",
          kGroups[g], std::sqrt(sum / count), report.residual_to_record_noise[g],
          report.record_noise_levels[g]));
    }
  }
  for (PlantParameter k : options.fit) {
    if (k == kRotorHeight || k == kRotorDragCoefficient || k == kRollingMomentCoefficient ||
        k == kInflowDragCoefficient) {
      continue;
    }
    if (theta[k] <= -0.9 * scaling.start[k] / scaling.scale[k] * (1.0 - 1e-9)) {
      report.mismatch.push_back(
          fmt::format("{} ended at the fit's bound, a tenth of its start value {:.4g}",
                      parameter_key(k), scaling.start[k]));
    }
  }

  // Identifiability: the information about the parameters once the nodes have absorbed what
  // they can (tuner/identify/marginal_information.h), normalised to a unit diagonal; a relative
  // eigenvalue below 1e-12 (a singular value of the Jacobian below 1e-6 of the largest) is a
  // direction the flight cannot see.
  Eigen::MatrixXd information = marginal_information(jacobian, free, node_size);
  std::vector<bool> identifiable(free, true);
  // The Subset manifold's tangent space, and so the covariance and the Jacobian's parameter
  // columns, holds the free parameters in index order, whatever the order of options.fit.
  std::vector<int> free_index(options.fit.begin(), options.fit.end());
  std::sort(free_index.begin(), free_index.end());
  Eigen::VectorXd unit(free);
  for (int col = 0; col < free; ++col) {
    const double d = information(col, col);
    unit[col] = d > 0.0 ? 1.0 / std::sqrt(d) : 0.0;
    if (!(d > 0.0)) {
      identifiable[col] = false;
      report.unidentifiable.push_back(fmt::format("{}: the flight does not depend on it at all",
                                                  parameter_table()[free_index[col]].key));
    }
  }
  information = unit.asDiagonal() * information * unit.asDiagonal();
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen(information);
  const Eigen::VectorXd& values = eigen.eigenvalues();  // Increasing.
  const double largest = values[free - 1];
  for (int k = 0; k < free; ++k) {
    const double relative = largest > 0.0 ? std::max(0.0, values[k]) / largest : 0.0;
    if (relative >= 1e-12) continue;
    const Eigen::VectorXd direction = eigen.eigenvectors().col(k);
    std::vector<int> involved;
    for (int col = 0; col < free; ++col) {
      if (std::abs(direction[col]) > 0.1 && identifiable[col]) involved.push_back(col);
    }
    if (involved.empty()) continue;
    for (int col : involved) identifiable[col] = false;
    report.unidentifiable.push_back(fmt::format(
        "{}: the flight sees only a combination of them (relative singular value {:.2g})",
        joined_keys(involved, free_index), std::sqrt(relative)));
  }

  // The covariance of the free parameters (in the manifold's tangent space: free_index's order)
  // is the inverse of that information: the parameters' block of (J'J)^-1, the nodes'
  // uncertainty in it (the Schur complement's identity). It is the block Ceres' Covariance
  // returns, without Ceres' factorisation of the whole J (a sparse QR that needs more memory
  // than the fit). The weights are the measured noise levels, so no further scale. A direction
  // the flight cannot see has no finite variance: then there are no standard deviations.
  Eigen::MatrixXd c =
      Eigen::MatrixXd::Constant(free, free, std::numeric_limits<double>::quiet_NaN());
  report.covariance_ok = largest > 0.0 && values[0] >= 1e-12 * largest;
  if (report.covariance_ok) {
    const Eigen::MatrixXd& v = eigen.eigenvectors();
    c = unit.asDiagonal() * v * values.cwiseInverse().asDiagonal() * v.transpose() *
        unit.asDiagonal();
  }

  report.plant = start;
  for (const PlantParameter k : options.fit) {
    const int col =
        static_cast<int>(std::find(free_index.begin(), free_index.end(), k) - free_index.begin());
    FittedParameter f;
    f.parameter = k;
    f.key = parameter_table()[k].key;
    f.start = scaling.start[k];
    f.value = scaling.start[k] + theta[k] * scaling.scale[k];
    const double var = c(col, col);
    f.std_dev = report.covariance_ok ? std::sqrt(std::max(0.0, var)) * scaling.scale[k]
                                     : std::numeric_limits<double>::quiet_NaN();
    f.identifiable = identifiable[col];
    *parameter_table()[k].field(report.plant) = f.value;
    report.parameters.push_back(f);
  }
  for (std::string& problem : physical_range_problems(report.plant, options.fit)) {
    report.mismatch.push_back(std::move(problem));
  }
  return report;
}

}  // namespace quadtune
