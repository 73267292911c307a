// The two plants as the rollout loop sees them: a state, its odometry, its rotor speeds, and a
// step under a rotor command and a wind. Internal to sim/.
#pragma once

#include <cmath>

#include "sim/crazys_plant.h"
#include "sim/design_plant.h"

namespace quadtune {

template <typename T>
class DesignFlight {
 public:
  DesignFlight(const PlantParams& shared, const LaneConstants<T>& lanes, double step_s,
               const Eigen::Vector3d& start)
      : plant_(shared, lanes), step_s_(step_s), x_(DesignPlant<T>::initial_state(start)) {}
  Measurement<T> measure() const { return DesignPlant<T>::measure(x_); }
  const Vec4<T>& rotor_speed() const { return rotor_speed_; }
  // The angles' sines and cosines serve the tilt check and then the next step's first RK4
  // stage: computed once per state.
  T tilt_cosine() {
    const typename DesignPlant<T>::Trig& t = trig();
    return t.c[0] * t.c[1];
  }
  MaskOf<T> on_ground() const { return uniform_mask<T>(false); }  // No ground in eqs (1)-(6).
  MaskOf<T> finite() const {
    using std::isfinite;
    MaskOf<T> ok = uniform_mask<T>(true);
    for (int i = 0; i < 12; ++i) ok = ok && isfinite(x_[i]);
    return ok;
  }
  GroundContact<T> step(const Vec4<T>& command, const Vec3<T>& /*wind: no aerodynamics*/) {
    rotor_speed_ = command;  // Instant motors.
    plant_.step(x_, trig(), command, step_s_);
    trig_valid_ = false;
    return {uniform_mask<T>(false), T(0.0)};
  }

 private:
  const typename DesignPlant<T>::Trig& trig() {
    if (!trig_valid_) {
      trig_ = DesignPlant<T>::trig_of(x_);
      trig_valid_ = true;
    }
    return trig_;
  }

  DesignPlant<T> plant_;
  double step_s_;
  typename DesignPlant<T>::State x_;
  typename DesignPlant<T>::Trig trig_;
  bool trig_valid_ = false;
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
  Measurement<T> measure() const { return CrazySPlant<T>::measure(s_); }
  const Vec4<T>& rotor_speed() const { return s_.rotor_speed_rad_s; }
  T tilt_cosine() const { return CrazySPlant<T>::tilt_cosine(s_); }
  MaskOf<T> on_ground() const { return s_.on_ground; }
  MaskOf<T> finite() const {
    using std::isfinite;
    MaskOf<T> ok = uniform_mask<T>(true);
    for (int i = 0; i < 13; ++i) ok = ok && isfinite(s_.body[i]);
    for (int i = 0; i < 4; ++i) ok = ok && isfinite(s_.rotor_speed_rad_s[i]);
    return ok;
  }
  GroundContact<T> step(const Vec4<T>& command, const Vec3<T>& wind) {
    return plant_.step(s_, command, wind);
  }

 private:
  CrazySPlant<T> plant_;
  CrazySState<T> s_;
};

}  // namespace quadtune
