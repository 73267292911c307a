// Quintic waypoint trajectories (seed section IV.A).
//
// Between consecutive waypoints (t_a, p_a) and (t_b, p_b) each axis follows the quintic that
// starts and ends with the waypoint's position and zero velocity and acceleration. The seed
// finds its coefficients by inverting the 6x6 boundary-value system; with zero end velocities and
// accelerations that system has the closed-form solution used here,
//   p(t) = p_a + (p_b - p_a) (10 s^3 - 15 s^4 + 6 s^5),  s = (t - t_a) / (t_b - t_a),
// which the tests check against the seed's linear system. The desired yaw follows the same
// quintic between the waypoints' yaws, the difference taken as written, not wrapped (0 then
// 6.2832 is a full turn). Before the first waypoint the reference holds the first waypoint,
// after the last one it holds the last.
#pragma once

#include <cstddef>
#include <vector>

#include <Eigen/Core>

namespace quadtune {

struct Waypoint {
  double time_s;
  Eigen::Vector3d position_m;  // World frame, z up.
  double yaw_rad = 0.0;        // World frame, ZYX yaw.
};

// Desired position, velocity and acceleration at one instant (world frame), and the desired yaw
// with its first two derivatives.
struct ReferencePoint {
  Eigen::Vector3d position_m;
  Eigen::Vector3d velocity_m_s;
  Eigen::Vector3d acceleration_m_s2;
  double yaw_rad = 0.0;
  double yaw_rate_rad_s = 0.0;
  double yaw_acceleration_rad_s2 = 0.0;
};

class QuinticTrajectory {
 public:
  // Throws std::invalid_argument unless there are at least two waypoints, every value is finite
  // and the times strictly increase; the message names the waypoint.
  explicit QuinticTrajectory(std::vector<Waypoint> waypoints);

  ReferencePoint sample(double time_s) const;

  // sample() for a caller whose times mostly increase, as a rollout's do: the segment of the
  // last sample is carried to the next instead of searched for (the search was a twentieth of a
  // design-plant batch rollout). The same values as sample() at any time, in any order: an
  // earlier time than the last starts again from the first segment.
  class Cursor {
   public:
    // Keep `trajectory` alive while the cursor is used.
    explicit Cursor(const QuinticTrajectory& trajectory) : trajectory_(&trajectory) {}
    ReferencePoint sample(double time_s) {
      const std::vector<Waypoint>& w = trajectory_->waypoints_;
      if (time_s <= w.front().time_s) return trajectory_->hold(w.front());
      if (time_s >= w.back().time_s) return trajectory_->hold(w.back());
      if (time_s < w[segment_].time_s) segment_ = 0;
      // To the segment [w_i, w_i+1) that holds the time; the bound only matters for a NaN.
      while (segment_ + 2 < w.size() && !(time_s < w[segment_ + 1].time_s)) ++segment_;
      return trajectory_->evaluate(trajectory_->segments_[segment_], time_s);
    }

   private:
    const QuinticTrajectory* trajectory_;
    std::size_t segment_ = 0;  // Index of the last sample's segment.
  };

  double start_time() const { return waypoints_.front().time_s; }
  double end_time() const { return waypoints_.back().time_s; }
  const std::vector<Waypoint>& waypoints() const { return waypoints_; }
  // Some waypoint's yaw is non-zero: the reference turns the vehicle somewhere.
  bool has_yaw() const { return has_yaw_; }

 private:
  // What sample() needs of the segment [a, b], computed once: the rollout loop samples the
  // reference every control period, and three divisions a sample were a tenth of a batch step.
  struct Segment {
    double start_s;
    double inverse_duration;         // 1 / (t_b - t_a)
    Eigen::Vector3d start_m;         // p_a
    Eigen::Vector3d displacement_m;  // p_b - p_a
    double start_yaw_rad;            // psi_a
    double yaw_change_rad;           // psi_b - psi_a
  };

  // The reference resting at `w`, before the first waypoint or after the last.
  static ReferencePoint hold(const Waypoint& w) {
    return {w.position_m, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), w.yaw_rad, 0.0, 0.0};
  }
  // The reference at time t within segment g.
  static ReferencePoint evaluate(const Segment& g, double t) {
    const double rate = g.inverse_duration;  // ds/dt
    const double s = (t - g.start_s) * rate;
    const double s2 = s * s;
    const double s3 = s2 * s;
    // Shape h(s) = 10 s^3 - 15 s^4 + 6 s^5 and its derivatives with respect to s.
    const double h = s3 * (10.0 + s * (-15.0 + 6.0 * s));
    const double dh = s2 * (30.0 + s * (-60.0 + 30.0 * s));
    const double ddh = s * (60.0 + s * (-180.0 + 120.0 * s));
    const Eigen::Vector3d& delta = g.displacement_m;
    const double dh_dt = dh * rate, ddh_dt2 = ddh * (rate * rate);
    const double turn = g.yaw_change_rad;
    return {g.start_m + h * delta,      dh_dt * delta, ddh_dt2 * delta,
            g.start_yaw_rad + h * turn, dh_dt * turn,  ddh_dt2 * turn};
  }

  std::vector<Waypoint> waypoints_;
  std::vector<Segment> segments_;  // segments_[i] runs from waypoint i to waypoint i + 1.
  bool has_yaw_ = false;
};

// The same waypoints (times, positions and yaws, by value): trajectories that fly alike.
bool same_waypoints(const QuinticTrajectory& a, const QuinticTrajectory& b);

// `trajectory` with every waypoint time multiplied by `factor` (> 0 and finite; 0.5 flies it
// twice as fast); times only, so the path and the yaws are the same. Factor 1 gives the same
// trajectory bit for bit. Throws std::invalid_argument as the constructor does, or for a bad
// factor.
QuinticTrajectory time_scaled(const QuinticTrajectory& trajectory, double factor);

// The course handout's five-segment flight: take off to 1 m in 5 s, then a 1 m square at 1 m
// height, 15 s a side, ending above the start at t = 65 s.
QuinticTrajectory default_trajectory();

}  // namespace quadtune
