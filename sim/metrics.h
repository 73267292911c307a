// What a flight is judged by. All are computed from the true plant state at every control
// instant (not from the noisy odometry), over the part of the flight that was flown.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>

#include <Eigen/Core>

#include "core/scalar.h"

namespace quadtune {

struct Metrics {
  double rms_position_error_m = 0.0;                           // sqrt(mean |p - p_d|^2)
  double max_position_error_m = 0.0;                           // max |p - p_d|
  Eigen::Vector3d rms_axis_error_m = Eigen::Vector3d::Zero();  // sqrt(mean e_x^2) etc.
  // sqrt(mean of (phi - phi_d)^2 + (theta - theta_d)^2 + wrap(psi - psi_d)^2), psi_d the
  // reference's yaw.
  double rms_attitude_error_rad = 0.0;
  double rms_yaw_error_rad = 0.0;       // sqrt(mean wrap(psi - psi_d)^2): the heading error.
  double saturation_fraction = 0.0;     // Share of control steps with any rotor command clamped.
  double peak_rotor_speed_rad_s = 0.0;  // Largest rotor speed the plant reached.
  // Mean rotor speed (all four rotors) over the hold after the last waypoint; over the last
  // second of the flight when there is no hold.
  double final_rotor_speed_rad_s = 0.0;
  // Chattering: total variation of the rotor speed commands per second, averaged over the rotors,
  //   (1 / (4 T)) sum_k sum_i |w_cmd_i[k] - w_cmd_i[k-1]|   (rad/s per s).
  // A smooth flight along this trajectory scores a few rad/s^2; switching across the boundary layer
  // or amplified sensor noise scores orders of magnitude more.
  double chattering_rad_s2 = 0.0;
  // Control effort: RMS deviation of the rotor speed commands from the hover speed (rad/s).
  double control_effort_rad_s = 0.0;
  // The tilt the outer loop commands (body z from world z at the desired roll and pitch), over
  // the control steps: its 99th percentile (to the histogram's resolution, 0.06 deg at 40 deg),
  // its maximum, and the shares of steps above the commanded-tilt limit and
  // peak (SimulationOptions::max_commanded_tilt_rad, _peak_rad). An outer loop whose requests
  // exceed what the vehicle can follow is a tilt command pinned at a limit, not tracking.
  double commanded_tilt_p99_deg = 0.0;
  double commanded_tilt_max_deg = 0.0;
  double commanded_tilt_over_limit_fraction = 0.0;
  double commanded_tilt_over_peak_fraction = 0.0;
  // The heading error |psi - psi_d| (wrapped): its largest value, and the share of control steps
  // above the heading limit (SimulationOptions::max_heading_error_rad).
  double max_yaw_error_rad = 0.0;
  double yaw_error_over_limit_fraction = 0.0;
  double flown_time_s = 0.0;
};

// A histogram of sin^2 of the commanded tilt per lane, for its percentiles without storing the
// flight: uniform bins in sin^2, which are finest (in degrees) around 45 deg, where limits lie.
template <int Lanes>
class TiltHistogram {
 public:
  static constexpr int kBins = 1024;

  // One sample per lane where `active`: sin^2 in [0, 1] goes to bin floor(sin2 kBins), 1 to
  // the last bin, NaN to bin 0. The bins are found for all lanes at once in vector arithmetic
  // (a floor, a clamp, and the bin read off the low bits of bin + 2^52), so that only the
  // increments are per lane.
  template <typename T>
  void add(const T& sin2, const MaskOf<T>& active) {
    using std::floor;
    constexpr double kTwoTo52 = 4503599627370496.0;
    const T scaled = sin2 * static_cast<double>(kBins);
    // NaN fails the comparison and lands in bin 0.
    const T bin = select(scaled >= 1.0, min_of(floor(scaled), T(kBins - 1.0)), T(0.0));
    const BitsOf<T> index = BitsTraits<T>::of(T(bin + kTwoTo52)) & (kBins - 1);
    if (all(active)) {
      for (int l = 0; l < Lanes; ++l) ++counts_[l][bit_lane(index, l)];
    } else {
      for (int l = 0; l < Lanes; ++l) {
        if (lane(active, l)) ++counts_[l][bit_lane(index, l)];
      }
    }
  }
  // The `share` quantile of the lane's samples (as sin^2; the nearest-rank sample,
  // ceil(share n)), placed within its bin by linear interpolation of the count, or 0 without
  // samples.
  double quantile_sin2(int lane_index, double share) const {
    long total = 0;
    for (const std::uint32_t c : counts_[lane_index]) total += c;
    if (total == 0) return 0.0;
    const long needed = static_cast<long>(std::ceil(share * static_cast<double>(total) - 1e-9));
    long seen = 0;
    for (int bin = 0; bin < kBins; ++bin) {
      const long in_bin = counts_[lane_index][bin];
      if (seen + in_bin >= needed) {
        const double within = static_cast<double>(needed - seen) / static_cast<double>(in_bin);
        return (bin + within) / kBins;
      }
      seen += in_bin;
    }
    return 1.0;
  }

 private:
  static std::uint64_t bit_lane(std::uint64_t bits, int) { return bits; }
  template <typename Bits>
  static std::uint64_t bit_lane(const Bits& bits, int l) {
    return bits[l];
  }

  std::array<std::array<std::uint32_t, kBins>, Lanes> counts_{};
};

// Degrees of a tilt from sin^2 of it.
inline double tilt_deg_of_sin2(double sin2) {
  return std::asin(std::sqrt(std::clamp(sin2, 0.0, 1.0))) * 57.29577951308232;
}

// Accumulates Metrics sample by sample, for one rollout (T = double) or for lanes of rollouts,
// each lane only while `active`. No allocation; sums in a fixed order.
template <typename T>
class MetricsAccumulator {
 public:
  // Samples at or after `final_window_start_s` count toward the final rotor speed; a commanded
  // tilt above `tilt_limit_rad` (`tilt_peak_rad`) counts toward the over-limit (-peak) share, a
  // heading error above `heading_limit_rad` toward the heading's.
  MetricsAccumulator(double final_window_start_s, double hover_speed_rad_s, double tilt_limit_rad,
                     double tilt_peak_rad, double heading_limit_rad)
      : final_window_start_s_(final_window_start_s),
        hover_speed_(hover_speed_rad_s),
        tilt_limit_sin2_(std::sin(tilt_limit_rad) * std::sin(tilt_limit_rad)),
        tilt_peak_sin2_(std::sin(tilt_peak_rad) * std::sin(tilt_peak_rad)),
        heading_limit_rad_(heading_limit_rad) {}

  void add(double time_s, const Vec3<T>& position_error_m, const Vec3<T>& attitude_error_rad,
           const Vec4<T>& rotor_command_rad_s, const Vec4<T>& rotor_speed_rad_s,
           const MaskOf<T>& saturated, const T& commanded_tilt_sin2, const MaskOf<T>& active) {
    using std::abs;
    auto accumulate = [&](T& sum, const T& x) { sum = select(active, T(sum + x), sum); };
    max_tilt_sin2_ = select(active, max_of(max_tilt_sin2_, commanded_tilt_sin2), max_tilt_sin2_);
    accumulate(over_tilt_steps_, select(commanded_tilt_sin2 > tilt_limit_sin2_, T(1.0), T(0.0)));
    accumulate(over_peak_steps_, select(commanded_tilt_sin2 > tilt_peak_sin2_, T(1.0), T(0.0)));
    tilt_histogram_.add(commanded_tilt_sin2, active);
    for (int i = 0; i < 3; ++i)
      accumulate(sum_sq_axis_[i], position_error_m[i] * position_error_m[i]);
    const T err2 = squared_norm(position_error_m);
    max_err2_ = select(active, max_of(max_err2_, err2), max_err2_);
    accumulate(sum_sq_attitude_, squared_norm(attitude_error_rad));
    accumulate(sum_sq_yaw_, attitude_error_rad[2] * attitude_error_rad[2]);
    const T heading_error = abs(attitude_error_rad[2]);
    max_yaw_ = select(active, max_of(max_yaw_, heading_error), max_yaw_);
    accumulate(over_heading_steps_, select(heading_error > heading_limit_rad_, T(1.0), T(0.0)));
    accumulate(saturated_steps_, select(saturated, T(1.0), T(0.0)));
    const T fastest = max_of(max_of(rotor_speed_rad_s[0], rotor_speed_rad_s[1]),
                             max_of(rotor_speed_rad_s[2], rotor_speed_rad_s[3]));
    peak_speed_ = select(active, max_of(peak_speed_, fastest), peak_speed_);
    if (started_) {
      T change = abs(T(rotor_command_rad_s[0] - previous_command_[0]));
      for (int i = 1; i < 4; ++i)
        change = change + abs(T(rotor_command_rad_s[i] - previous_command_[i]));
      accumulate(variation_, change);
    }
    for (int i = 0; i < 4; ++i) {
      previous_command_[i] = select(active, rotor_command_rad_s[i], previous_command_[i]);
    }
    T effort = T(0.0);
    for (int i = 0; i < 4; ++i) {
      const T d = rotor_command_rad_s[i] - hover_speed_;
      effort = effort + d * d;
    }
    accumulate(effort_sum_sq_, effort);
    if (time_s >= final_window_start_s_) {
      const T mean_speed = (((rotor_speed_rad_s[0] + rotor_speed_rad_s[1]) + rotor_speed_rad_s[2]) +
                            rotor_speed_rad_s[3]) /
                           4.0;
      accumulate(final_speed_sum_, mean_speed);
      accumulate(final_samples_, T(1.0));
    }
    accumulate(samples_, T(1.0));
    started_ = true;
  }

  // The metrics of lane `lane_index`, whose samples cover `flown_time_s` of flight.
  Metrics finish(int lane_index, double flown_time_s) const {
    auto at = [lane_index](const T& x) { return lane(x, lane_index); };
    Metrics m;
    m.flown_time_s = flown_time_s;
    const double n = at(samples_);
    if (n == 0.0) return m;
    for (int i = 0; i < 3; ++i) m.rms_axis_error_m[i] = std::sqrt(at(sum_sq_axis_[i]) / n);
    m.rms_position_error_m =
        std::sqrt(((at(sum_sq_axis_[0]) + at(sum_sq_axis_[1])) + at(sum_sq_axis_[2])) / n);
    m.max_position_error_m = std::sqrt(at(max_err2_));
    m.rms_attitude_error_rad = std::sqrt(at(sum_sq_attitude_) / n);
    m.rms_yaw_error_rad = std::sqrt(at(sum_sq_yaw_) / n);
    m.saturation_fraction = at(saturated_steps_) / n;
    m.peak_rotor_speed_rad_s = at(peak_speed_);
    const double final_samples = at(final_samples_);
    m.final_rotor_speed_rad_s = final_samples > 0.0 ? at(final_speed_sum_) / final_samples : 0.0;
    m.chattering_rad_s2 = flown_time_s > 0.0 ? at(variation_) / (4.0 * flown_time_s) : 0.0;
    m.control_effort_rad_s = std::sqrt(at(effort_sum_sq_) / (4.0 * n));
    const double max_tilt_sin2 = at(max_tilt_sin2_);
    m.commanded_tilt_max_deg = tilt_deg_of_sin2(max_tilt_sin2);
    m.commanded_tilt_p99_deg =
        tilt_deg_of_sin2(std::min(tilt_histogram_.quantile_sin2(lane_index, 0.99), max_tilt_sin2));
    m.commanded_tilt_over_limit_fraction = at(over_tilt_steps_) / n;
    m.commanded_tilt_over_peak_fraction = at(over_peak_steps_) / n;
    m.max_yaw_error_rad = at(max_yaw_);
    m.yaw_error_over_limit_fraction = at(over_heading_steps_) / n;
    return m;
  }

 private:
  double final_window_start_s_;
  double hover_speed_;
  double tilt_limit_sin2_;
  double tilt_peak_sin2_;
  double heading_limit_rad_;
  bool started_ = false;
  T samples_ = T(0.0);
  T sum_sq_axis_[3] = {T(0.0), T(0.0), T(0.0)};
  T max_err2_ = T(0.0);
  T sum_sq_attitude_ = T(0.0);
  T sum_sq_yaw_ = T(0.0);
  T saturated_steps_ = T(0.0);
  T peak_speed_ = T(0.0);
  T variation_ = T(0.0);
  Vec4<T> previous_command_ = Vec4<T>::Constant(T(0.0));
  T effort_sum_sq_ = T(0.0);
  T final_speed_sum_ = T(0.0);
  T final_samples_ = T(0.0);
  T max_tilt_sin2_ = T(0.0);
  T over_tilt_steps_ = T(0.0);
  T over_peak_steps_ = T(0.0);
  T max_yaw_ = T(0.0);
  T over_heading_steps_ = T(0.0);
  TiltHistogram<kLaneCount<T>> tilt_histogram_;
};

}  // namespace quadtune
