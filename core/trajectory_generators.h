// Stop-and-go trajectories made from a few numbers. Each generator returns a QuinticTrajectory,
// which comes to rest (zero velocity and acceleration) at every waypoint, so a generated path is
// flown point to point, stopping at each. Every one starts at t = 0 on the ground (z = 0) below its
// first point in the air and takes off vertically to it: the vehicle starts at rest at the
// trajectory's first position. Times in s, lengths in m, angles in rad, world frame (z up).
// Generators trust their shapes (core/trajectory_spec.h checks the values people give);
// QuinticTrajectory's constructor throws std::invalid_argument for waypoints it cannot fly.
#pragma once

#include <cstdint>

#include <Eigen/Core>

#include "core/trajectory.h"

namespace quadtune {

// Peak speed and acceleration of the rest-to-rest quintic h(s) = 10 s^3 - 15 s^4 + 6 s^5 over a
// distance d in time T: max h' = h'(1/2) = 15/8, max |h''| = h''((3 - sqrt 3) / 6) = 10 / sqrt 3,
// so |v| <= (15/8) d / T and |a| <= (10 / sqrt 3) d / T^2.
inline constexpr double kQuinticPeakSpeed = 15.0 / 8.0;
inline constexpr double kQuinticPeakAcceleration = 5.773502691896258;  // 10 / sqrt(3)

// The shortest T for which the quintic over distance d keeps within both bounds:
//   T = max((15/8) d / max_speed, sqrt((10 / sqrt 3) d / max_acceleration)),
// at which the binding bound is met with equality. d >= 0, bounds > 0.
double shortest_quintic_duration(double distance_m, double max_speed_m_s,
                                 double max_acceleration_m_s2);

// Take off to `height_m` in `takeoff_s`, move by `move_m` in `duration_s` (turning by `yaw_rad`),
// then rest there `settle_s` (no last waypoint when 0).
struct StepShape {
  Eigen::Vector3d move_m{1.0, 0.0, 0.0};
  double duration_s = 3.0;
  double height_m = 1.0;
  double takeoff_s = 5.0;
  double settle_s = 5.0;
  double yaw_rad = 0.0;
};
QuinticTrajectory step_trajectory(const StepShape& shape);

// How a closed curve is flown: `points` waypoints a lap at theta = 2 pi k / points, `segment_s`
// apart, for `laps` laps, at `height_m`, after a take-off of `takeoff_s` to its first point.
struct CurveLaps {
  int points = 8;
  double segment_s = 1.25;
  int laps = 1;
  double height_m = 1.0;
  double takeoff_s = 5.0;
};

// Counter-clockwise on the circle of `radius_m` about the z axis, from (radius, 0, height). With
// `tangent_heading` the yaw points along the direction of travel (pi/2 ahead of the waypoint's
// angle, growing lap after lap, not wrapped), else it stays 0.
struct CircleShape {
  double radius_m = 0.5;
  bool tangent_heading = false;
  CurveLaps curve;
};
QuinticTrajectory circle_trajectory(const CircleShape& shape);

// The lemniscate of Gerono x = a sin(theta), y = a sin(theta) cos(theta) (a = size: lobes reach
// x = +-a, y = +-a/2), through the origin.
struct Figure8Shape {
  double size_m = 0.5;
  CurveLaps curve;
};
QuinticTrajectory figure8_trajectory(const Figure8Shape& shape);

// x = ax sin(fx theta + phase), y = ay sin(fy theta), z = height + az sin(fz theta) (whole
// frequencies close the curve after each lap).
struct LissajousShape {
  Eigen::Vector3d amplitude_m{0.5, 0.5, 0.0};
  Eigen::Vector3d frequency{3.0, 2.0, 1.0};
  double phase_rad = 0.0;
  CurveLaps curve{.points = 24, .segment_s = 1.0};
};
QuinticTrajectory lissajous_trajectory(const LissajousShape& shape);

// Take off to (0, 0, height), then `segments` waypoints drawn uniformly in the cube of edge
// `box_m` centred there, each reached in shortest_quintic_duration(distance, max_speed,
// max_acceleration) (the take-off's `takeoff_s` is as given). With `max_yaw_rad` > 0 each drawn
// waypoint's yaw is uniform in [-max_yaw, max_yaw]. The positions and the yaws come from two
// streams of their own seeded from `seed` (core/random.h), so a seed gives the same waypoints on
// every platform, and the yaw bound does not move them.
struct RandomShape {
  std::uint64_t seed = 0;
  int segments = 6;
  double max_speed_m_s = 0.3;
  double max_acceleration_m_s2 = 1.0;
  double box_m = 1.0;
  double height_m = 1.0;
  double takeoff_s = 5.0;
  double max_yaw_rad = 0.0;
};
QuinticTrajectory random_trajectory(const RandomShape& shape);

}  // namespace quadtune
