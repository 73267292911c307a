// The space the optimisers search: the 14 gains, mapped to the unit box.
//
// Every gain is positive, and what matters about a gain is its order of magnitude (a switching
// gain of 100 against 200 is as different as 10 against 20), so each free gain is searched in
// log space: u in [0, 1] maps to g = lo (hi / lo)^u. Ties make roll and pitch share their gains
// (k3 = k2, lambda3 = lambda2, b3 = b2), which the vehicle's symmetry (Ix = Iy, square layout)
// justifies; then only k2, lambda2, b2 are searched. Gains that are not free keep the start value.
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
};

// A factor of 20 either side of the published set (kd from 0.05 to 20), and of 100 for the
// boundary layers (0.01 to 100): wide enough that nothing sensible is excluded (a tune of the
// default scenario puts the roll/pitch layer near 30, past a factor of 20), narrow enough that
// the log-space search does not waste its budget on absurd controllers.
GainBounds default_gain_bounds();

class SearchSpace {
 public:
  // `free[i]` says whether gain i varies. With `tie_roll_pitch`, a free k2 also sets k3 (and so
  // on); k3, lambda3 and b3 are then never searched on their own. Throws std::invalid_argument
  // for bounds that are not 0 < lo < hi, finite, or a start outside the bounds of a free gain.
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

 private:
  GainBounds bounds_;
  bool tie_roll_pitch_;
  Gains start_;
  std::vector<int> coordinates_;  // Gain index searched by each coordinate.
};

// "kp,kd,k2" or "all" -> which gains are free; throws std::invalid_argument naming a bad name.
std::array<bool, kGainCount> parse_free_gains(const std::string& list);

// Overrides bounds with "name=lo:hi" entries; throws std::invalid_argument.
void apply_bound_override(const std::string& entry, GainBounds& bounds);

}  // namespace quadtune
