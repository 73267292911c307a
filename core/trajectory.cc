#include "core/trajectory.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

namespace quadtune {

QuinticTrajectory::QuinticTrajectory(std::vector<Waypoint> waypoints)
    : waypoints_(std::move(waypoints)) {
  if (waypoints_.size() < 2) {
    throw std::invalid_argument(
        fmt::format("trajectory has {} waypoint(s): at least two are needed", waypoints_.size()));
  }
  for (std::size_t i = 0; i < waypoints_.size(); ++i) {
    const Waypoint& w = waypoints_[i];
    if (!std::isfinite(w.time_s) || !w.position_m.allFinite() || !std::isfinite(w.yaw_rad)) {
      throw std::invalid_argument(
          fmt::format("waypoint {}: time, position and yaw must be finite", i));
    }
    has_yaw_ = has_yaw_ || w.yaw_rad != 0.0;
    if (i > 0 && !(w.time_s > waypoints_[i - 1].time_s)) {
      throw std::invalid_argument(fmt::format(
          "waypoint {}: time {} s does not come after waypoint {}'s {} s; times must strictly "
          "increase",
          i, w.time_s, i - 1, waypoints_[i - 1].time_s));
    }
    if (i > 0 && !std::isfinite(1.0 / (w.time_s - waypoints_[i - 1].time_s))) {
      throw std::invalid_argument(fmt::format(
          "waypoint {}: time {} s is too close to waypoint {}'s {} s for a segment between them", i,
          w.time_s, i - 1, waypoints_[i - 1].time_s));
    }
  }
  for (std::size_t i = 0; i + 1 < waypoints_.size(); ++i) {
    const Waypoint &a = waypoints_[i], &b = waypoints_[i + 1];
    segments_.push_back({a.time_s, 1.0 / (b.time_s - a.time_s), a.position_m,
                         b.position_m - a.position_m, a.yaw_rad, b.yaw_rad - a.yaw_rad});
  }
}

ReferencePoint QuinticTrajectory::sample(double t) const {
  if (t <= waypoints_.front().time_s) return hold(waypoints_.front());
  if (t >= waypoints_.back().time_s) return hold(waypoints_.back());
  // First waypoint strictly after t; the segment is [it - 1, it].
  const auto after =
      std::upper_bound(waypoints_.begin(), waypoints_.end(), t,
                       [](double time, const Waypoint& w) { return time < w.time_s; });
  return evaluate(segments_[static_cast<std::size_t>(after - waypoints_.begin()) - 1], t);
}

bool same_waypoints(const QuinticTrajectory& a, const QuinticTrajectory& b) {
  if (&a == &b) return true;
  const std::vector<Waypoint>&wa = a.waypoints(), &wb = b.waypoints();
  if (wa.size() != wb.size()) return false;
  for (std::size_t i = 0; i < wa.size(); ++i) {
    if (wa[i].time_s != wb[i].time_s || wa[i].position_m != wb[i].position_m ||
        wa[i].yaw_rad != wb[i].yaw_rad) {
      return false;
    }
  }
  return true;
}

QuinticTrajectory time_scaled(const QuinticTrajectory& trajectory, double factor) {
  if (!std::isfinite(factor) || factor <= 0.0) {
    throw std::invalid_argument(
        fmt::format("time-scale = {}: must be a finite number > 0", factor));
  }
  std::vector<Waypoint> waypoints = trajectory.waypoints();
  for (Waypoint& w : waypoints) w.time_s *= factor;
  return QuinticTrajectory(std::move(waypoints));
}

QuinticTrajectory default_trajectory() {
  return QuinticTrajectory({{0.0, {0.0, 0.0, 0.0}},
                            {5.0, {0.0, 0.0, 1.0}},
                            {20.0, {1.0, 0.0, 1.0}},
                            {35.0, {1.0, 1.0, 1.0}},
                            {50.0, {0.0, 1.0, 1.0}},
                            {65.0, {0.0, 0.0, 1.0}}});
}

}  // namespace quadtune
