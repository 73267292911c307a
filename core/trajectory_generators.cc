#include "core/trajectory_generators.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "core/random.h"

namespace quadtune {

namespace {

constexpr double kTwoPi = 6.283185307179586;
constexpr double kHalfPi = 1.5707963267948966;

// Tags of the random generator's streams, mixed with its seed.
constexpr std::uint64_t kPositionStream = 0x77617970;  // "wayp"
constexpr std::uint64_t kYawStream = 0x796177;         // "yaw"

// The ground below `first` at t = 0 and `first` at `takeoff_s`, yaws 0 and `first_yaw_rad`.
std::vector<Waypoint> take_off_to(const Eigen::Vector3d& first, double takeoff_s,
                                  double first_yaw_rad = 0.0) {
  return {{0.0, {first.x(), first.y(), 0.0}, 0.0}, {takeoff_s, first, first_yaw_rad}};
}

// Take-off, then the waypoints of the closed curve `at(theta)` as `c` flies it; `yaw(theta)`
// their yaws.
template <typename At, typename Yaw>
QuinticTrajectory laps_of(const CurveLaps& c, At at, Yaw yaw) {
  std::vector<Waypoint> w = take_off_to(at(0.0), c.takeoff_s, yaw(0.0));
  for (int k = 1; k <= c.points * c.laps; ++k) {
    const double theta = kTwoPi * k / c.points;
    w.push_back({c.takeoff_s + k * c.segment_s, at(theta), yaw(theta)});
  }
  return QuinticTrajectory(std::move(w));
}

}  // namespace

double shortest_quintic_duration(double distance_m, double max_speed_m_s,
                                 double max_acceleration_m_s2) {
  return std::max(kQuinticPeakSpeed * distance_m / max_speed_m_s,
                  std::sqrt(kQuinticPeakAcceleration * distance_m / max_acceleration_m_s2));
}

QuinticTrajectory step_trajectory(const StepShape& s) {
  const Eigen::Vector3d top(0.0, 0.0, s.height_m);
  std::vector<Waypoint> w = take_off_to(top, s.takeoff_s);
  const double arrival_s = s.takeoff_s + s.duration_s;
  w.push_back({arrival_s, top + s.move_m, s.yaw_rad});
  if (s.settle_s > 0.0) w.push_back({arrival_s + s.settle_s, top + s.move_m, s.yaw_rad});
  return QuinticTrajectory(std::move(w));
}

QuinticTrajectory circle_trajectory(const CircleShape& s) {
  return laps_of(
      s.curve,
      [&](double theta) {
        return Eigen::Vector3d(s.radius_m * std::cos(theta), s.radius_m * std::sin(theta),
                               s.curve.height_m);
      },
      [&](double theta) { return s.tangent_heading ? theta + kHalfPi : 0.0; });
}

QuinticTrajectory figure8_trajectory(const Figure8Shape& s) {
  return laps_of(
      s.curve,
      [&](double theta) {
        const double sine = std::sin(theta);
        return Eigen::Vector3d(s.size_m * sine, s.size_m * sine * std::cos(theta),
                               s.curve.height_m);
      },
      [](double) { return 0.0; });
}

QuinticTrajectory lissajous_trajectory(const LissajousShape& s) {
  const Eigen::Vector3d& a = s.amplitude_m;
  const Eigen::Vector3d& f = s.frequency;
  return laps_of(
      s.curve,
      [&](double theta) {
        return Eigen::Vector3d(a.x() * std::sin(f.x() * theta + s.phase_rad),
                               a.y() * std::sin(f.y() * theta),
                               s.curve.height_m + a.z() * std::sin(f.z() * theta));
      },
      [](double) { return 0.0; });
}

QuinticTrajectory random_trajectory(const RandomShape& s) {
  RandomEngine positions(derive_seed({s.seed, kPositionStream}));
  RandomEngine yaws(derive_seed({s.seed, kYawStream}));
  const Eigen::Vector3d centre(0.0, 0.0, s.height_m);
  std::vector<Waypoint> w = take_off_to(centre, s.takeoff_s);
  for (int k = 0; k < s.segments; ++k) {
    Eigen::Vector3d p;
    for (int i = 0; i < 3; ++i) p[i] = centre[i] + s.box_m * (uniform01(positions) - 0.5);
    const double yaw = s.max_yaw_rad > 0.0 ? s.max_yaw_rad * (2.0 * uniform01(yaws) - 1.0) : 0.0;
    const double duration = shortest_quintic_duration((p - w.back().position_m).norm(),
                                                      s.max_speed_m_s, s.max_acceleration_m_s2);
    w.push_back({w.back().time_s + duration, p, yaw});
  }
  return QuinticTrajectory(std::move(w));
}

}  // namespace quadtune
