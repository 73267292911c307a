// Element-wise helpers that the dynamics and the controller are written against.
//
// The hot code is templated on its scalar type T (Drake's convention): T = double flies one
// rollout, T = Lanes<W> (core/lanes.h) flies W in lock-step. Branches on values are select()
// (or skip, on any()/all(), work no lane needs) and products and reductions are written out, so
// that both instantiations perform the same operations in the same order and give the same bits.
#pragma once

#include <Eigen/Core>

#include "core/lanes.h"

namespace quadtune {

template <typename T>
using Vec3 = Eigen::Matrix<T, 3, 1>;
template <typename T>
using Vec4 = Eigen::Matrix<T, 4, 1>;
template <typename T>
using Mat3 = Eigen::Matrix<T, 3, 3>;

template <typename T>
T max_of(const T& a, const T& b) {
  return select(a > b, a, b);
}
template <typename T>
T min_of(const T& a, const T& b) {
  return select(a < b, a, b);
}
template <typename T>
T clamp(const T& x, double lo, double hi) {
  return select(x < lo, T(lo), select(x > hi, T(hi), x));
}

// Wraps an angle to (-pi, pi]. (A multiplication by 1 / 2pi, not a division by 2pi: the
// quotient only picks the whole number of turns.) When every lane's angle is within +-3 rad (the
// attitude errors of a flight that has not failed) the result is angle + 0, which is what the
// formula gives there (+0 included): the test is a well-predicted branch, so the controller does
// not wait on the rounding arithmetic.
template <typename T>
T wrap_angle(const T& angle_rad) {
  using std::abs;
  using std::ceil;
  constexpr double kTwoPi = 6.283185307179586476925286766559;
  constexpr double kInverseTwoPi = 0.159154943091895335768883763372514;
  constexpr double kPi = 3.141592653589793238462643383279;
  if (all(abs(angle_rad) < 3.0)) return angle_rad + 0.0;
  return angle_rad - kTwoPi * ceil((angle_rad - kPi) * kInverseTwoPi);
}

// The boundary-layer saturation of the seed, sat(s / b) = clamp(s / b, -1, 1), given 1 / b: the
// controller multiplies by the reciprocal it computed once instead of dividing every period.
template <typename T, typename B>
T boundary_layer_sat(const T& s, const B& inverse_b) {
  return clamp(T(s * inverse_b), -1.0, 1.0);
}

// |v|^2 and |v| in a fixed order (Eigen's reductions may reorder when they vectorise).
template <typename T>
T squared_norm(const Vec3<T>& v) {
  return v[0] * v[0] + v[1] * v[1] + v[2] * v[2];
}
template <typename T>
T norm(const Vec3<T>& v) {
  using std::sqrt;
  return sqrt(squared_norm(v));
}

// R v and R^T v, written out for the same reason.
template <typename T>
Vec3<T> rotate(const Mat3<T>& r, const Vec3<T>& v) {
  return Vec3<T>(r(0, 0) * v[0] + r(0, 1) * v[1] + r(0, 2) * v[2],
                 r(1, 0) * v[0] + r(1, 1) * v[1] + r(1, 2) * v[2],
                 r(2, 0) * v[0] + r(2, 1) * v[1] + r(2, 2) * v[2]);
}
template <typename T>
Vec3<T> rotate_back(const Mat3<T>& r, const Vec3<T>& v) {
  return Vec3<T>(r(0, 0) * v[0] + r(1, 0) * v[1] + r(2, 0) * v[2],
                 r(0, 1) * v[0] + r(1, 1) * v[1] + r(2, 1) * v[2],
                 r(0, 2) * v[0] + r(1, 2) * v[1] + r(2, 2) * v[2]);
}
template <typename T>
Vec3<T> cross(const Vec3<T>& a, const Vec3<T>& b) {
  return Vec3<T>(a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]);
}

// A value per lane from an array of kLaneCount<T> doubles.
template <typename T>
T from_lanes(const double* values) {
  T x;
  for (int i = 0; i < kLaneCount<T>; ++i) lane(x, i) = values[i];
  return x;
}

}  // namespace quadtune
