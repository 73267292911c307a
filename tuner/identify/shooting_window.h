// The residuals of one multiple-shooting window of a recorded flight (tuner/identify/
// identification.h): the window's start state is an unknown of the fit (a shooting node), tied
// to the record by a prior residual at the window's first sample, and the plant
// (tuner/identify/rigid_body_prediction.h) flown from it predicts every later sample of the
// window, each compared with the record.
//
// A node holds p_W (0..2), v_W (3..5), a small rotation dtheta_B from the recorded attitude
// (6..8: q_WB = q_WB,recorded (x) exp(dtheta_B / 2), so the node is Euclidean and needs no
// manifold), w_B (9..11) and, when the rotors are driven by their commands from the node's own
// speeds, the four rotor speeds (12..15). A residual has the node's layout, the attitude as the
// small body-axis rotation from the record to the prediction, each channel over its noise level.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

#include <Eigen/Core>
#include <ceres/rotation.h>

#include "tuner/identify/rigid_body_prediction.h"

namespace quadtune::identify {

// What drives the rotors inside the fit.
enum class RotorDrive {
  // Commands and speeds recorded: the commands through the motor lag from the node's speeds.
  kCommandsFromNodeSpeeds,
  // Commands alone: the commands through the motor lag, the speed at a window's start from the
  // commands before it (a warm-up long enough for the start value to be forgotten).
  kCommandsFromHistory,
  // Speeds alone: the recorded speeds, linear between samples.
  kRecordedSpeeds,
};

inline int node_size_of(RotorDrive drive) {
  return drive == RotorDrive::kCommandsFromNodeSpeeds ? 16 : 12;
}

// One recorded sample in the fit's coordinates.
struct Measurement {
  double time_s;
  Eigen::Vector3d position_m, velocity_m_s;
  Eigen::Vector4d attitude;  // q_WB (w, x, y, z).
  Eigen::Vector3d body_rate_rad_s;
  Eigen::Vector4d rotor_speed_rad_s, rotor_command_rad_s;  // NaN when not recorded.
};

// Noise levels of the channel groups: position (m), velocity (m/s), attitude (rad), body rate
// (rad/s), rotor speed (rad/s).
using NoiseLevels = std::array<double, 5>;
inline int group_of_channel(int channel) { return channel < 12 ? channel / 3 : 4; }

struct WindowSpan {
  int warmup_first;  // The first command of the motor warm-up (kCommandsFromHistory).
  int first;         // The node's sample.
  int last;          // The last predicted sample.
};

struct WindowContext {
  const std::vector<Measurement>* samples;
  const NoiseLevels* noise;
  RotorDrive drive;
  double gravity_m_s2, max_rotor_speed_rad_s, max_step_s;
};

// The body's state at a node.
template <typename T>
BodyState<T> body_state_of_node(const T* node, const Measurement& at) {
  BodyState<T> s;
  for (int i = 0; i < 3; ++i) {
    s[i] = node[i];
    s[3 + i] = node[3 + i];
    s[10 + i] = node[9 + i];
  }
  T turn[4], q[4];
  ceres::AngleAxisToQuaternion(node + 6, turn);
  const T recorded[4] = {T(at.attitude[0]), T(at.attitude[1]), T(at.attitude[2]),
                         T(at.attitude[3])};
  ceres::QuaternionProduct(recorded, turn, q);
  for (int i = 0; i < 4; ++i) s[6 + i] = q[i];
  return s;
}

// The 12 body channels of a state against a measurement, over the noise levels.
template <typename T>
void body_residual(const BodyState<T>& s, const Measurement& m, const NoiseLevels& noise,
                   T* residual) {
  for (int i = 0; i < 3; ++i) {
    residual[i] = (s[i] - m.position_m[i]) / noise[0];
    residual[3 + i] = (s[3 + i] - m.velocity_m_s[i]) / noise[1];
    residual[9 + i] = (s[10 + i] - m.body_rate_rad_s[i]) / noise[3];
  }
  // The rotation from the recorded to the predicted attitude, 2 vec(q_rec^-1 q_pred).
  const T pw = s[6], px = s[7], py = s[8], pz = s[9];
  const double rw = m.attitude[0], rx = -m.attitude[1], ry = -m.attitude[2],
               rz = -m.attitude[3];  // The conjugate.
  const T ew = rw * pw - rx * px - ry * py - rz * pz;
  const T sign = ew < T(0.0) ? T(-1.0) : T(1.0);  // The same rotation either way.
  residual[6] = T(2.0) * sign * (rw * px + rx * pw + ry * pz - rz * py) / noise[2];
  residual[7] = T(2.0) * sign * (rw * py - rx * pz + ry * pw + rz * px) / noise[2];
  residual[8] = T(2.0) * sign * (rw * pz + rx * py - ry * px + rz * pw) / noise[2];
}

// Interval j -> j + 1 in steps of at most max_step_s.
inline int steps_of(double interval_s, double max_step_s) {
  return std::max(1, static_cast<int>(std::ceil(interval_s / max_step_s - 1e-9)));
}

// The prior: the node against the record at its own sample (kNode residuals).
template <int kNode>
class NodePrior {
 public:
  NodePrior(const WindowContext& context, int sample) : c_(context), sample_(sample) {}

  template <typename T>
  bool operator()(const T* node, T* residual) const {
    const Measurement& m = (*c_.samples)[sample_];
    body_residual(body_state_of_node(node, m), m, *c_.noise, residual);
    for (int i = 12; i < kNode; ++i) {
      residual[i] = (node[i] - m.rotor_speed_rad_s[i - 12]) / (*c_.noise)[4];
    }
    return true;
  }

 private:
  WindowContext c_;
  int sample_;
};

// The prediction from the node over the window: (last - first) x kNode residuals, sample by
// sample, for the parameters theta (physical through `physical`) and the node.
template <int kNode, typename Scaling>
class ShootingWindow {
 public:
  ShootingWindow(const WindowContext& context, WindowSpan span, const Scaling& scaling)
      : c_(context), span_(span), scaling_(scaling) {}

  int residual_count() const { return (span_.last - span_.first) * kNode; }

  template <typename T>
  bool operator()(const T* theta, const T* node, T* residual) const {
    const std::vector<Measurement>& samples = *c_.samples;
    const Params<T> p = scaling_.physical(theta);
    BodyState<T> s = body_state_of_node(node, samples[span_.first]);
    Eigen::Matrix<T, 4, 1> speed;
    if (c_.drive == RotorDrive::kCommandsFromNodeSpeeds) {
      // Only a node of 16 holds rotor speeds (node_size_of); a 12-value window never has this
      // drive, and the guard keeps its instantiation from indexing past the node.
      if constexpr (kNode >= 16) {
        for (int i = 0; i < 4; ++i) speed[i] = node[12 + i];
      } else {
        return false;
      }
    } else if (c_.drive == RotorDrive::kCommandsFromHistory) {
      speed = samples[span_.warmup_first]
                  .rotor_command_rad_s.cwiseMin(c_.max_rotor_speed_rad_s)
                  .template cast<T>();
      for (int j = span_.warmup_first; j < span_.first; ++j) {
        const double interval = samples[j + 1].time_s - samples[j].time_s;
        const int steps = steps_of(interval, c_.max_step_s);
        for (int n = 0; n < steps; ++n) {
          speed = motor_step(speed, samples[j].rotor_command_rad_s, p, c_.max_rotor_speed_rad_s,
                             interval / steps)
                      .end;
        }
      }
    }
    for (int j = span_.first; j < span_.last; ++j) {
      const double interval = samples[j + 1].time_s - samples[j].time_s;
      const int steps = steps_of(interval, c_.max_step_s);
      const double dt = interval / steps;
      for (int n = 0; n < steps; ++n) {
        if (c_.drive == RotorDrive::kRecordedSpeeds) {
          const Eigen::Vector4d& a = samples[j].rotor_speed_rad_s;
          const Eigen::Vector4d& b = samples[j + 1].rotor_speed_rad_s;
          auto at = [&](double f) { return Eigen::Vector4d(a + f * (b - a)); };
          const RotorSpeedsOverStep<double> w{at(double(n) / steps), at((n + 0.5) / steps),
                                              at(double(n + 1) / steps)};
          body_step(s, w, p, c_.gravity_m_s2, dt);
        } else {
          const RotorSpeedsOverStep<T> w =
              motor_step(speed, samples[j].rotor_command_rad_s, p, c_.max_rotor_speed_rad_s, dt);
          body_step(s, w, p, c_.gravity_m_s2, dt);
          speed = w.end;
        }
      }
      const Measurement& m = samples[j + 1];
      T* r = residual + (j - span_.first) * kNode;
      body_residual(s, m, *c_.noise, r);
      for (int i = 12; i < kNode; ++i) {
        r[i] = (speed[i - 12] - m.rotor_speed_rad_s[i - 12]) / (*c_.noise)[4];
      }
    }
    return true;
  }

 private:
  WindowContext c_;
  WindowSpan span_;
  const Scaling& scaling_;
};

}  // namespace quadtune::identify
