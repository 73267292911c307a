// Sequential desaturation of the rotor commands: PX4's ControlAllocationSequentialDesaturation
// with airmode off (mixAirmodeDisabled, mixYaw), in the rotors' w^2, in which the allocation is
// linear. Where the wrench U asks for rotor speeds outside [w_min, w_max], clamping each rotor on
// its own changes all four axes at once: a roll torque at full thrust loses thrust and yaw with
// it, and a yaw torque can take the roll authority. Desaturation instead gives up, in turn:
//   1. thrust, lowered (never raised) until no rotor is above its top, with roll and pitch;
//   2. roll, then pitch, scaled back until they fit;
//   3. yaw, mixed in last and scaled back until it fits (with the rotors' top raised by a margin
//      of the range for it: PX4 keeps some yaw at full thrust with MINIMUM_YAW_MARGIN, 15 %),
//      then the thrust lowered again for what that margin took.
// Each axis moves along its own column of the allocation A (core/mixer.h), which changes that
// axis alone. The gain along a column is PX4's: over the rotors outside their limits, the least
// and the largest step that brings each back, added (a compromise when rotors need opposite
// steps), applied once in full and once more at half of what is then left. Whatever is still
// outside the limits after the passes is clamped by the caller.
#pragma once

#include <array>

#include "core/mixer.h"
#include "core/scalar.h"

namespace quadtune {

class Desaturation {
 public:
  // `min_squared_speed`, `max_squared_speed`: the rotors' limits, w_min^2 and w_max^2;
  // `yaw_margin`: the share of that range the yaw pass may go above the top.
  Desaturation(const Allocation& allocation, double min_squared_speed, double max_squared_speed,
               double yaw_margin)
      : min_(min_squared_speed),
        max_(max_squared_speed),
        yaw_max_(max_squared_speed + yaw_margin * (max_squared_speed - min_squared_speed)) {
    for (int axis = 0; axis < 4; ++axis) {
      for (int i = 0; i < 4; ++i) {
        column_[axis][i] = Allocation::sign(axis, i) * allocation.magnitude(axis);
        inverse_column_[axis][i] = 1.0 / column_[axis][i];
      }
    }
  }

  // The rotors' w^2 for the wrench U = (u1, u2, u3, u4), desaturated as above (not yet clamped).
  template <typename T>
  Vec4<T> squared_speeds(const Vec4<T>& wrench) const {
    return mix(wrench, yaw_max_);
  }
  // The same with `margin_share` (in [0, 1], per lane) of the yaw margin.
  template <typename T>
  Vec4<T> squared_speeds(const Vec4<T>& wrench, const T& margin_share) const {
    return mix(wrench, T(max_ + margin_share * (yaw_max_ - max_)));
  }

  // The step along `axis`'s column that desaturates q best (PX4's computeDesaturationGain): over
  // the rotors outside [min, top], the steps that bring each back to its limit; the smallest
  // (or 0) plus the largest (or 0).
  template <typename T, typename Top>
  T gain(const Vec4<T>& q, int axis, const Top& top) const {
    T least = T(0.0), largest = T(0.0);
    for (int i = 0; i < 4; ++i) {
      const T below = (min_ - q[i]) * inverse_column_[axis][i];
      const T above = (top - q[i]) * inverse_column_[axis][i];
      const T step = select(q[i] < min_, below, select(q[i] > top, above, T(0.0)));
      least = min_of(least, step);
      largest = max_of(largest, step);
    }
    return least + largest;
  }

 private:
  static constexpr int kThrust = 0, kRoll = 1, kPitch = 2, kYaw = 3;

  // The passes, the yaw pass's top `yaw_top` (a double, or one per lane).
  template <typename T, typename Top>
  Vec4<T> mix(const Vec4<T>& wrench, const Top& yaw_top) const {
    Vec4<T> q;
    for (int i = 0; i < 4; ++i) {
      q[i] = (column_[0][i] * wrench[0] + column_[1][i] * wrench[1]) + column_[2][i] * wrench[2];
    }
    desaturate(q, kThrust, max_, true);
    desaturate(q, kRoll, max_, false);
    desaturate(q, kPitch, max_, false);
    for (int i = 0; i < 4; ++i) q[i] = q[i] + column_[kYaw][i] * wrench[3];
    desaturate(q, kYaw, yaw_top, false);
    desaturate(q, kThrust, max_, true);
    return q;
  }

  // One axis's pass (PX4's desaturateActuators): the gain in full, then half of the gain left.
  // `lower_only`: a lane whose first gain would raise the axis (thrust: the column is positive)
  // is left as it is.
  template <typename T, typename Top>
  void desaturate(Vec4<T>& q, int axis, const Top& top, bool lower_only) const {
    const T first = gain(q, axis, top);
    const MaskOf<T> moves = lower_only ? MaskOf<T>(!(first > 0.0)) : uniform_mask<T>(true);
    const T applied = select(moves, first, T(0.0));
    for (int i = 0; i < 4; ++i) q[i] = q[i] + applied * column_[axis][i];
    const T second = select(moves, T(0.5 * gain(q, axis, top)), T(0.0));
    for (int i = 0; i < 4; ++i) q[i] = q[i] + second * column_[axis][i];
  }

  double min_, max_;
  double yaw_max_;  // The top for the yaw pass: max_ raised by the yaw margin.
  std::array<std::array<double, 4>, 4> column_;          // column_[axis][i] = A(i, axis).
  std::array<std::array<double, 4>, 4> inverse_column_;  // 1 / A(i, axis).
};

}  // namespace quadtune
