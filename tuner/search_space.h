// The space the optimisers search: the 14 gains and the controller's extra gains, mapped to the
// unit box.
//
// Every gain of the seed's law is positive, and what matters about a gain is its order of
// magnitude (a switching gain of 100 against 200 is as different as 10 against 20), so each free
// gain is searched in log space: u in [0, 1] maps to g = lo (hi / lo)^u. The extra gains that are
// scales (sigmoid sharpness, super-twisting gains, smoothing widths) are too; the offsets (the
// sigmoid's p) are searched linearly, g = lo + (hi - lo) u. Ties make roll and pitch share their
// gains (k3 = k2, lambda3 = lambda2, b3 = b2, and each extra gain of the pitch law its roll
// twin's), which the vehicle's symmetry (Ix = Iy, square layout) justifies; then only the roll
// gains are searched. Gains that are not free keep the start value.
#pragma once

#include <array>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/gains.h"
#include "tuner/optimizer.h"

namespace quadtune {

struct GainBounds {
  std::array<double, kGainCount> lower;
  std::array<double, kGainCount> upper;
  // The controller's extra gains, in extra_gain_specs(controller) order.
  ControllerKind controller = ControllerKind::kSeed;
  std::array<double, kMaxExtraGains> extra_lower{};
  std::array<double, kMaxExtraGains> extra_upper{};
};

// A factor of 20 either side of the published set (kd from 0.05 to 20), and of 100 for the
// boundary layers (0.01 to 100): wide enough that nothing sensible is excluded (a tune of the
// default scenario puts the roll/pitch layer near 30, past a factor of 20), narrow enough that
// the log-space search does not waste its budget on absurd controllers. The extra gains take
// the bounds of their law (core/controllers/controller_kind.cc).
GainBounds default_gain_bounds(ControllerKind controller = ControllerKind::kSeed);

class SearchSpace {
 public:
  // `free[i]` says whether gain i of gain_names(start.controller) varies. With
  // `tie_roll_pitch`, a free roll gain also sets its pitch twin; the pitch gains are then never
  // searched on their own. Throws std::invalid_argument for bounds that are not lo < hi, finite
  // (and 0 < lo for a log-scaled gain), bounds of another controller than the start's, or a
  // start outside the bounds of a free gain.
  SearchSpace(const GainBounds& bounds, const std::vector<bool>& free, bool tie_roll_pitch,
              const Gains& start);
  // The 14 gains' flags; every extra gain of the start's controller is free.
  SearchSpace(const GainBounds& bounds, const std::array<bool, kGainCount>& free,
              bool tie_roll_pitch, const Gains& start);

  int dimension() const { return static_cast<int>(coordinates_.size()); }
  Box unit_box() const;
  // Names of the searched gains, in coordinate order.
  std::vector<std::string> coordinate_names() const;

  Gains to_gains(const Eigen::VectorXd& u) const;
  // Coordinates of `gains` (free gains clamped into their bounds).
  Eigen::VectorXd to_coordinates(const Gains& gains) const;
  const Gains& start() const { return start_; }
  Eigen::VectorXd start_coordinates() const { return to_coordinates(start_); }

  // Gain i of gain_names(start.controller): its bounds, and whether it is searched in log space.
  double lower(int i) const;
  double upper(int i) const;
  bool log_scaled(int i) const;

 private:
  int tied_to(int i) const;

  GainBounds bounds_;
  bool tie_roll_pitch_;
  Gains start_;
  std::vector<std::string_view> names_;  // gain_names(start.controller).
  std::vector<int> coordinates_;         // Gain index searched by each coordinate.
};

// "kp,kd,k2", "alpha1" or "all" -> which gains of gain_names(controller) are free; throws
// std::invalid_argument naming a bad name (or one of another controller).
std::vector<bool> parse_free_gains(const std::string& list, ControllerKind controller);
// The 14 gains only (the seed's law).
std::array<bool, kGainCount> parse_free_gains(const std::string& list);

// Overrides bounds with "name=lo:hi" entries (a gain of bounds.controller); throws
// std::invalid_argument.
void apply_bound_override(const std::string& entry, GainBounds& bounds);

}  // namespace quadtune
