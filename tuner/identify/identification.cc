#include "tuner/identify/identification.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <stdexcept>

#include <Eigen/SVD>
#include <ceres/ceres.h>
#include <fmt/format.h>

#include "core/value_checks.h"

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

struct Window {
  int first;  // Sample index of the window's start.
  int last;   // ... and its end.
};

// The residual of one window: the predicted state at its last sample minus the recorded one,
// each over its noise level.
class WindowResidual {
 public:
  static constexpr int kResiduals = IdentifyReport::kStates;

  WindowResidual(const FlightRecord& record, Window window, const ParameterScaling& scaling,
                 const IdentifyOptions& options, double gravity, double max_speed)
      : record_(record),
        window_(window),
        scaling_(scaling),
        options_(options),
        gravity_(gravity),
        max_speed_(max_speed) {}

  template <typename T>
  bool operator()(const T* theta, T* residual) const {
    const Params<T> p = scaling_.physical(theta);
    const std::vector<FlightSample>& samples = record_.samples;
    const FlightSample& first = samples[window_.first];
    BodyState<T> s;
    const Eigen::Vector4d q = quaternion_of(first.euler_rad);
    const Eigen::Vector3d rates = body_rates_of(first.euler_rad, first.euler_rate_rad_s);
    for (int i = 0; i < 3; ++i) {
      s[i] = T(first.position_m[i]);
      s[3 + i] = T(first.velocity_m_s[i]);
      s[10 + i] = T(rates[i]);
    }
    for (int i = 0; i < 4; ++i) s[6 + i] = T(q[i]);
    Eigen::Matrix<T, 4, 1> speed = first.rotor_speed_rad_s.cast<T>();
    for (int j = window_.first; j < window_.last; ++j) {
      const double interval = samples[j + 1].time_s - samples[j].time_s;
      const int steps =
          std::max(1, static_cast<int>(std::ceil(interval / options_.max_step_s - 1e-9)));
      const double dt = interval / steps;
      for (int n = 0; n < steps; ++n) {
        if (record_.has_commands) {
          const RotorSpeedsOverStep<T> w =
              motor_step(speed, samples[j].rotor_command_rad_s, p, max_speed_, dt);
          body_step(s, w, p, gravity_, dt);
          speed = w.end;
        } else {
          // Without commands: the recorded speeds, linear between samples.
          const Eigen::Vector4d& a = samples[j].rotor_speed_rad_s;
          const Eigen::Vector4d& b = samples[j + 1].rotor_speed_rad_s;
          auto at = [&](double f) { return Eigen::Vector4d(a + f * (b - a)); };
          const RotorSpeedsOverStep<double> w{at(double(n) / steps), at((n + 0.5) / steps),
                                              at(double(n + 1) / steps)};
          body_step(s, w, p, gravity_, dt);
        }
      }
    }
    const FlightSample& last = samples[window_.last];
    for (int i = 0; i < 3; ++i) {
      residual[i] = (s[i] - last.position_m[i]) / options_.sigma_position_m;
      residual[3 + i] = (s[3 + i] - last.velocity_m_s[i]) / options_.sigma_velocity_m_s;
    }
    // Attitude: the rotation from the recorded to the predicted attitude, as a small angle
    // about the body axes, 2 vec(q_rec^-1 q_pred).
    const Eigen::Vector4d r = quaternion_of(last.euler_rad);
    const T pw = s[6], px = s[7], py = s[8], pz = s[9];
    const double rw = r[0], rx = -r[1], ry = -r[2], rz = -r[3];  // The conjugate.
    const T ew = rw * pw - rx * px - ry * py - rz * pz;
    const T sign = ew < T(0.0) ? T(-1.0) : T(1.0);  // The same rotation either way.
    const T ex = rw * px + rx * pw + ry * pz - rz * py;
    const T ey = rw * py - rx * pz + ry * pw + rz * px;
    const T ez = rw * pz + rx * py - ry * px + rz * pw;
    residual[6] = 2.0 * sign * ex / options_.sigma_attitude_rad;
    residual[7] = 2.0 * sign * ey / options_.sigma_attitude_rad;
    residual[8] = 2.0 * sign * ez / options_.sigma_attitude_rad;
    const Eigen::Vector3d last_rates = body_rates_of(last.euler_rad, last.euler_rate_rad_s);
    for (int i = 0; i < 3; ++i) {
      residual[9 + i] = (s[10 + i] - last_rates[i]) / options_.sigma_rate_rad_s;
    }
    for (int i = 0; i < 4; ++i) {
      residual[12 + i] =
          record_.has_commands
              ? T((speed[i] - last.rotor_speed_rad_s[i]) / options_.sigma_rotor_speed_rad_s)
              : T(0.0);
    }
    return true;
  }

  double scale_of(int i) const {
    if (i < 3) return options_.sigma_position_m;
    if (i < 6) return options_.sigma_velocity_m_s;
    if (i < 9) return options_.sigma_attitude_rad;
    if (i < 12) return options_.sigma_rate_rad_s;
    return options_.sigma_rotor_speed_rad_s;
  }

 private:
  const FlightRecord& record_;
  Window window_;
  const ParameterScaling& scaling_;
  const IdentifyOptions& options_;
  double gravity_, max_speed_;
};

void check_options(const IdentifyOptions& o) {
  if (o.fit.empty()) throw std::invalid_argument("fit: name at least one parameter");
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
}

std::string joined_keys(const std::vector<int>& parameters, const std::vector<int>& free) {
  std::string out;
  for (std::size_t i = 0; i < parameters.size(); ++i) {
    out += (i == 0 ? "" : i + 1 == parameters.size() ? " and " : ", ");
    out += parameter_table()[free[parameters[i]]].key;
  }
  return out;
}

}  // namespace

const char* parameter_key(PlantParameter p) { return parameter_table()[p].key; }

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

  // Windows in the air.
  const std::vector<FlightSample>& samples = record.samples;
  const int n = static_cast<int>(samples.size());
  double lowest = std::numeric_limits<double>::infinity();
  for (const FlightSample& s : samples) lowest = std::min(lowest, s.position_m.z());
  const int stride = options.stride > 0 ? options.stride : options.horizon;
  std::vector<Window> windows;
  int skipped = 0;
  for (int first = 0; first + options.horizon < n; first += stride) {
    const Window w{first, first + options.horizon};
    bool airborne = true;
    for (int j = w.first; j <= w.last; ++j) {
      airborne = airborne && samples[j].position_m.z() > lowest + options.min_height_m;
    }
    if (airborne) {
      windows.push_back(w);
    } else {
      ++skipped;
    }
  }
  const int free = static_cast<int>(options.fit.size());
  const int needed = std::max(10, 5 * free);
  if (static_cast<int>(windows.size()) < needed) {
    const double duration = n > 1 ? samples.back().time_s - samples.front().time_s : 0.0;
    throw std::invalid_argument(fmt::format(
        "{} is too short to identify {} parameter(s): {} samples ({:.3g} s), {} window(s) of {} "
        "samples in the air (more than {} m above the lowest sample), at least {} needed; record "
        "a longer flight or shorten --horizon",
        record.source, free, n, duration, windows.size(), options.horizon, options.min_height_m,
        needed));
  }

  const ParameterScaling scaling(start);
  std::array<double, kParameterCount> theta{};
  ceres::Problem::Options problem_options;
  ceres::Problem problem(problem_options);
  for (const Window& w : windows) {
    auto* functor = new WindowResidual(record, w, scaling, options, start.crazys.gravity_m_s2,
                                       start.vehicle.max_rotor_speed_rad_s);
    auto* cost = new ceres::AutoDiffCostFunction<WindowResidual, WindowResidual::kResiduals,
                                                 kParameterCount>(functor);
    ceres::LossFunction* loss = nullptr;
    if (options.loss == IdentifyLoss::kHuber) loss = new ceres::HuberLoss(options.loss_scale);
    if (options.loss == IdentifyLoss::kCauchy) loss = new ceres::CauchyLoss(options.loss_scale);
    problem.AddResidualBlock(cost, loss, theta.data());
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
    const double lower = k == kRotorDragCoefficient || k == kRollingMomentCoefficient
                             ? -scaling.start[k] / scaling.scale[k]
                             : -0.9 * scaling.start[k] / scaling.scale[k];
    problem.SetParameterLowerBound(theta.data(), k, lower);
  }

  ceres::Solver::Options solver;
  solver.linear_solver_type = ceres::DENSE_QR;
  solver.max_num_iterations = options.max_iterations;
  solver.function_tolerance = 1e-12;
  solver.gradient_tolerance = 1e-14;
  solver.parameter_tolerance = 1e-12;
  solver.num_threads = 1;  // Bit-identical results; the windows are cheap.
  solver.logging_type = ceres::SILENT;
  ceres::Solver::Summary summary;
  ceres::Solve(solver, &problem, &summary);

  IdentifyReport report;
  report.windows = static_cast<int>(windows.size());
  report.samples = n;
  report.skipped_windows = skipped;
  report.used_commands = record.has_commands;
  report.iterations = static_cast<int>(summary.iterations.size()) - 1;
  report.initial_cost = summary.initial_cost;
  report.final_cost = summary.final_cost;
  report.converged = summary.termination_type == ceres::CONVERGENCE;
  report.termination = fmt::format(
      "{}: {}", ceres::TerminationTypeToString(summary.termination_type), summary.message);

  // The residuals' variance, for the covariance's scale: sum r^2 / (residuals - parameters).
  double cost = 0.0;
  std::vector<double> residuals;
  ceres::CRSMatrix jacobian;
  ceres::Problem::EvaluateOptions evaluate;
  evaluate.apply_loss_function = false;
  problem.Evaluate(evaluate, &cost, &residuals, nullptr, &jacobian);
  const int rows = static_cast<int>(residuals.size());
  const int effective_rows = record.has_commands ? rows : rows / 16 * 12;
  const double variance = 2.0 * cost / std::max(1, effective_rows - free);

  // Residual RMS per state, physical units.
  {
    const WindowResidual unit(record, windows[0], scaling, options, 0.0, 0.0);
    std::array<double, IdentifyReport::kStates> sum{};
    for (int r = 0; r < rows; ++r) sum[r % 16] += residuals[r] * residuals[r];
    for (int i = 0; i < 16; ++i) {
      report.residual_rms[i] = std::sqrt(sum[i] / report.windows) * unit.scale_of(i);
      if (i >= 12 && !record.has_commands) {
        report.residual_rms[i] = std::numeric_limits<double>::quiet_NaN();
      }
    }
  }

  // Covariance of the free parameters (Ceres, in the manifold's tangent space: the free ones in
  // order), scaled by the residuals' variance.
  ceres::Covariance::Options covariance_options;
  covariance_options.algorithm_type = ceres::DENSE_SVD;
  covariance_options.null_space_rank = -1;  // A pseudo-inverse where the flight is blind.
  covariance_options.min_reciprocal_condition_number = 1e-14;
  covariance_options.num_threads = 1;
  ceres::Covariance covariance(covariance_options);
  const std::vector<std::pair<const double*, const double*>> blocks = {
      {theta.data(), theta.data()}};
  std::vector<double> c(static_cast<std::size_t>(free * free),
                        std::numeric_limits<double>::quiet_NaN());
  report.covariance_ok =
      covariance.Compute(blocks, &problem) &&
      covariance.GetCovarianceBlockInTangentSpace(theta.data(), theta.data(), c.data());

  // Identifiability: the Jacobian's columns (tangent space: the free parameters) normalised.
  Eigen::MatrixXd j = Eigen::MatrixXd::Zero(rows, free);
  for (int r = 0; r < jacobian.num_rows; ++r) {
    for (int at = jacobian.rows[r]; at < jacobian.rows[r + 1]; ++at) {
      j(r, jacobian.cols[at]) = jacobian.values[at];
    }
  }
  std::vector<bool> identifiable(free, true);
  std::vector<int> free_index(options.fit.begin(), options.fit.end());
  for (int col = 0; col < free; ++col) {
    const double norm = j.col(col).norm();
    if (norm == 0.0) {
      identifiable[col] = false;
      report.unidentifiable.push_back(fmt::format("{}: the flight does not depend on it at all",
                                                  parameter_table()[free_index[col]].key));
      j.col(col).setZero();
    } else {
      j.col(col) /= norm;
    }
  }
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(j, Eigen::ComputeThinV);
  const Eigen::VectorXd& singular = svd.singularValues();
  for (int k = 0; k < free; ++k) {
    if (singular[0] == 0.0 || singular[k] / singular[0] >= 1e-6) continue;
    const Eigen::VectorXd direction = svd.matrixV().col(k);
    std::vector<int> involved;
    for (int col = 0; col < free; ++col) {
      if (std::abs(direction[col]) > 0.1 && identifiable[col]) involved.push_back(col);
    }
    if (involved.empty()) continue;
    for (int col : involved) identifiable[col] = false;
    report.unidentifiable.push_back(fmt::format(
        "{}: the flight sees only a combination of them (relative singular value {:.2g})",
        joined_keys(involved, free_index), singular[k] / singular[0]));
  }

  report.plant = start;
  for (int col = 0; col < free; ++col) {
    const PlantParameter k = options.fit[col];
    FittedParameter f;
    f.parameter = k;
    f.key = parameter_table()[k].key;
    f.start = scaling.start[k];
    f.value = scaling.start[k] + theta[k] * scaling.scale[k];
    const double var = c[static_cast<std::size_t>(col * free + col)];
    f.std_dev = report.covariance_ok ? std::sqrt(std::max(0.0, var * variance)) * scaling.scale[k]
                                     : std::numeric_limits<double>::quiet_NaN();
    f.identifiable = identifiable[col];
    *parameter_table()[k].field(report.plant) = f.value;
    report.parameters.push_back(f);
  }
  return report;
}

}  // namespace quadtune
