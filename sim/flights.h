// The two plants as the rollout loop sees them: a state, its odometry, its rotor speeds, and a
// step under a rotor command and a wind. Internal to sim/.
#pragma once

#include <cmath>

#include "sim/crazys_plant.h"
#include "sim/design_plant.h"

namespace quadtune {

// Per lane: are values[0..n) all finite? Their sum is finite exactly when they are (a NaN or an
// infinity carries through, inf - inf is NaN) unless finite values overflow it, far beyond any
// state a flight reaches before its failure limits stop it: one test instead of n.
template <typename T>
MaskOf<T> all_finite(const T* values, int n) {
  using std::isfinite;
  T sum = values[0];
  for (int i = 1; i < n; ++i) sum = sum + values[i];
  return isfinite(sum);
}

template <typename T>
class DesignFlight {
 public:
  DesignFlight(const PlantParams& shared, const LaneConstants<T>& lanes, double step_s,
               const Eigen::Vector3d& start)
      : plant_(shared, lanes),
        step_s_(step_s),
        x_(DesignPlant<T>::initial_state(start)),
        trig_(DesignPlant<T>::trig_of(x_)) {}
  Measurement<T> measure() const {
    Measurement<T> m = DesignPlant<T>::measure(x_);
    m.has_tilt_cosine = true;
    m.tilt_cosine = tilt_cosine();
    return m;
  }
  const Vec4<T>& rotor_speed() const { return rotor_speed_; }
  T tilt_cosine() const { return trig_.c[0] * trig_.c[1]; }
  TiltTrig<T> tilt_trig() const { return {{trig_.s[0], trig_.s[1]}, {trig_.c[0], trig_.c[1]}}; }
  MaskOf<T> on_ground() const { return uniform_mask<T>(false); }  // No ground in eqs (1)-(6).
  MaskOf<T> finite() const { return all_finite(x_.data(), 12); }
  GroundContact<T> step(const Vec4<T>& command, const Vec3<T>& /*wind: no aerodynamics*/) {
    rotor_speed_ = command;  // Instant motors.
    plant_.step(x_, trig_, command, step_s_);
    // The step carries the angles' sines and cosines along by angle addition; a full sincos
    // now and then keeps their rounding from accumulating over a long flight.
    if (++steps_ % kTrigAnchorSteps == 0) trig_ = DesignPlant<T>::trig_of(x_);
    return {uniform_mask<T>(false), T(0.0)};
  }

 private:
  static constexpr long kTrigAnchorSteps = 64;

  DesignPlant<T> plant_;
  double step_s_;
  typename DesignPlant<T>::State x_;
  typename DesignPlant<T>::Trig trig_;  // Of x_'s angles.
  long steps_ = 0;
  Vec4<T> rotor_speed_ = Vec4<T>::Constant(T(0.0));
};

template <typename T>
class CrazySFlight {
 public:
  // On the ground (z <= 0) the rotors start stopped, as in Gazebo; a flight that starts in the
  // air starts with the rotors at the plant's hover speed.
  CrazySFlight(const PlantParams& shared, const LaneConstants<T>& lanes, double step_s,
               const Eigen::Vector3d& start)
      : plant_(shared, lanes, step_s), s_(CrazySPlant<T>::initial_state(start)) {
    using std::sqrt;
    if (start.z() > 0.0) {
      const T hover =
          sqrt(lanes.mass_kg * shared.crazys.gravity_m_s2 / (4.0 * lanes.thrust_coefficient));
      s_.rotor_speed_rad_s = Vec4<T>::Constant(hover);
    }
  }
  Measurement<T> measure() { return odometry_.measure(s_); }
  const Vec4<T>& rotor_speed() const { return s_.rotor_speed_rad_s; }
  T tilt_cosine() const { return CrazySPlant<T>::tilt_cosine(s_); }
  TiltTrig<T> tilt_trig() const { return odometry_.tilt_trig(); }
  MaskOf<T> on_ground() const { return s_.on_ground; }
  MaskOf<T> finite() const {
    return all_finite(s_.body.data(), 13) && all_finite(s_.rotor_speed_rad_s.data(), 4);
  }
  GroundContact<T> step(const Vec4<T>& command, const Vec3<T>& wind) {
    return plant_.step(s_, command, wind);
  }

 private:
  CrazySPlant<T> plant_;
  CrazySState<T> s_;
  CrazySOdometry<T> odometry_;  // Carries the Euler angles from one measurement to the next.
};

}  // namespace quadtune
