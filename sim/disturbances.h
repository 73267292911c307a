// Disturbances of a flight, every one off by default and every random one seeded.
#pragma once

#include <cmath>
#include <cstdint>

#include <Eigen/Core>

#include "core/lane_random.h"
#include "core/scalar.h"

namespace quadtune {

// Air velocity in the world frame: a constant mean plus gusts, each axis an independent
// first-order Gauss-Markov (Ornstein-Uhlenbeck) process with standard deviation `gust_intensity`
// and correlation time `gust_time_constant` (the first-order form of the Dryden model). Only the
// CrazyS plant feels the air, through its rotor drag; the design model has no aerodynamics.
struct WindConfig {
  Eigen::Vector3d mean_m_s = Eigen::Vector3d::Zero();
  double gust_intensity_m_s = 0.0;    // Stationary standard deviation per axis (m/s).
  double gust_time_constant_s = 2.0;  // Correlation time (s).
};

// White Gaussian noise added to what the controller sees, standard deviation per channel.
struct OdometryNoise {
  double position_m = 0.0;
  double velocity_m_s = 0.0;
  double attitude_rad = 0.0;
  double rate_rad_s = 0.0;  // On the Euler-angle rates.
  bool any() const {
    return position_m > 0.0 || velocity_m_s > 0.0 || attitude_rad > 0.0 || rate_rad_s > 0.0;
  }
};

// The sensor noise of a flying Crazyflie as its odometry sees it: position 0.5 mm (motion
// capture), velocity 5 mm/s, attitude 1 mrad, Euler rates 5 mrad/s (the gyro's noise density,
// 0.01 deg/s/sqrt(Hz) on the MPU-9250 of the Crazyflie 2.0 and 0.014 on the BMI088 of the 2.1,
// over a 500 Hz band). Gazebo's CrazyS odometry has none: the seed flew noise-free.
inline OdometryNoise crazyflie_sensor_noise() {
  return {.position_m = 0.0005, .velocity_m_s = 0.005, .attitude_rad = 0.001, .rate_rad_s = 0.005};
}

// a and b added as independent noises: sigma = sqrt(sigma_a^2 + (scale sigma_b)^2) per channel.
inline OdometryNoise combined_noise(const OdometryNoise& a, const OdometryNoise& b, double scale) {
  auto add = [scale](double x, double y) { return std::hypot(x, scale * y); };
  return {add(a.position_m, b.position_m), add(a.velocity_m_s, b.velocity_m_s),
          add(a.attitude_rad, b.attitude_rad), add(a.rate_rad_s, b.rate_rad_s)};
}

struct Disturbances {
  WindConfig wind;
  OdometryNoise noise;
  int control_delay_steps = 0;  // Commands reach the motors this many control periods late.
};

inline constexpr int kMaxControlDelaySteps = 50;

// Throws std::invalid_argument naming the option that is not finite or out of range.
void validate(const Disturbances& disturbances);

// The gusts of kLaneCount<T> flights, sampled every plant step: each axis of each lane is the
// exact discretisation of its Ornstein-Uhlenbeck process,
//   g(t + h) = a g(t) + sigma sqrt(1 - a^2) n,  a = exp(-h / tau),
// started from its stationary distribution, with n from the lane's own stream. Lanes without
// gusts feel their steady wind exactly.
template <typename T>
class GustField {
 public:
  // configs[l] is lane l's wind. Draws the stationary start when any lane has gusts.
  GustField(const WindConfig* const* configs, double step_s, const std::uint64_t* seeds)
      : random_(seeds) {
    for (int l = 0; l < kLaneCount<T>; ++l) {
      const WindConfig& c = *configs[l];
      for (int i = 0; i < 3; ++i) lane(mean_[i], l) = c.mean_m_s[i];
      lane(sigma_, l) = c.gust_intensity_m_s;
      lane(decay_, l) = std::exp(-step_s / c.gust_time_constant_s);
      lane(innovation_, l) =
          c.gust_intensity_m_s * std::sqrt(-std::expm1(-2.0 * step_s / c.gust_time_constant_s));
      active_ = active_ || c.gust_intensity_m_s > 0.0;
    }
    gusty_ = sigma_ > 0.0;
    if (active_) {
      const Vec3<T> n = normals();
      for (int i = 0; i < 3; ++i) gust_[i] = sigma_ * n[i];
    }
  }

  // The wind for the coming step (world frame); then the gusts advance.
  Vec3<T> next() {
    if (!active_) return mean_;
    Vec3<T> wind;
    for (int i = 0; i < 3; ++i) wind[i] = select(gusty_, T(mean_[i] + gust_[i]), mean_[i]);
    const Vec3<T> n = normals();
    for (int i = 0; i < 3; ++i) gust_[i] = decay_ * gust_[i] + innovation_ * n[i];
    return wind;
  }

 private:
  Vec3<T> normals() {
    T n[3];
    random_.next(n);
    return Vec3<T>(n[0], n[1], n[2]);
  }

  LaneNormals<T> random_;
  Vec3<T> mean_, gust_ = Vec3<T>::Constant(T(0.0));
  T sigma_, decay_, innovation_;
  MaskOf<T> gusty_;
  bool active_ = false;
};

}  // namespace quadtune
