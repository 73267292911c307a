// The rollout loop, for one rollout (T = double) or for lanes of rollouts flown in lock-step
// (T = Lanes<W>). Internal to sim/; the public entry points are fly() and fly_batch().
//
// Per control period: check the true state against the failure limits, add odometry noise,
// update the controller, record metrics (and a trace row), then hold the command for the
// period's plant steps. A lane that fails stops contributing; the others fly on. Each lane draws
// its gusts and its noise from two streams of its own, in the same order as a lone rollout, so
// batching changes nothing in any lane's result.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>

#include "core/lane_math.h"
#include "core/lane_random.h"
#include "core/random.h"
#include "core/smc_controller.h"
#include "sim/disturbances.h"
#include "sim/flights.h"
#include "sim/metrics.h"
#include "sim/rollout.h"

namespace quadtune::detail {

// Tags of a flight's random streams, mixed with its scenario seed.
inline constexpr std::uint64_t kGustStream = 0x67757374;   // "gust"
inline constexpr std::uint64_t kNoiseStream = 0x6e6f6973;  // "nois"

// How long a vehicle may sit on the ground while its reference is above the touchdown height
// (FailureLimits::max_touchdown_height_m) before the flight fails as landed: the take-off lag of
// a slow but sound controller stays well below it.
inline constexpr double kMaxGroundedS = 1.0;

// Commands wait here `delay` control periods before they reach the motors, each lane its own
// delay. Until the first command is that old, the motors get the first one. One ring of lane
// vectors, so that a batch whose lanes share a delay (a tune's candidates on one plant) moves
// whole vectors; lanes of different delays read their own slot. Only copies: every lane gets
// the bits a lone rollout would.
template <typename T>
class CommandDelay {
 public:
  explicit CommandDelay(const int* delay_steps) {
    for (int l = 0; l < kLaneCount<T>; ++l) {
      delay_[l] = delay_steps[l];
      any_ = any_ || delay_[l] > 0;
      mixed_ = mixed_ || delay_[l] != delay_[0];
    }
  }
  bool any() const { return any_; }

  Vec4<T> push(const Vec4<T>& command) {
    // Slot max(0, count - delay) was written by that push and not since (delay < kSlots), and
    // before a command is delay old that is slot 0, the first command: no slot is read unwritten.
    buffer_[count_ % kSlots] = command;
    auto oldest = [&](int delay) { return buffer_[std::max<long>(0, count_ - delay) % kSlots]; };
    Vec4<T> late = oldest(delay_[0]);
    for (int l = 1; mixed_ && l < kLaneCount<T>; ++l) {
      const Vec4<T> own = oldest(delay_[l]);
      for (int i = 0; i < 4; ++i) lane(late[i], l) = lane(own[i], l);
    }
    ++count_;
    return late;
  }

 private:
  static constexpr long kSlots = kMaxControlDelaySteps + 1;
  int delay_[kLaneCount<T>];
  bool any_ = false;
  bool mixed_ = false;  // Lanes of more than one delay.
  long count_ = 0;
  std::array<Vec4<T>, kSlots> buffer_;
};

// Everything a lane owns beyond the shared state: its outcome.
struct LaneState {
  bool active = true;
  long flown_steps = 0;
  RolloutStatus status = RolloutStatus::kOk;
  FailureReason reason = FailureReason::kNone;
  double failure_time_s = 0.0;
  double failure_value = 0.0;
};

// Odometry noise: twelve normals a control period from each lane's own stream, added to the
// channels whose deviation is non-zero (x + 0 would turn a -0 into +0, so those stay as they are).
// Drawn kPeriods periods ahead, so that the sines and cosines of the attitude noise, which the
// tilt cosine needs (apply()), are computed a block at a time.
template <typename T>
class OdometryNoiseSource {
 public:
  OdometryNoiseSource(const OdometryNoise* const* noise, const std::uint64_t* seeds)
      : random_(seeds) {
    for (int l = 0; l < kLaneCount<T>; ++l) {
      lane(sigma_[0], l) = noise[l]->position_m;
      lane(sigma_[1], l) = noise[l]->velocity_m_s;
      lane(sigma_[2], l) = noise[l]->attitude_rad;
      lane(sigma_[3], l) = noise[l]->rate_rad_s;
      any_ = any_ || noise[l]->any();
      uniform_attitude_ = uniform_attitude_ && noise[l]->attitude_rad == noise[0]->attitude_rad;
    }
    for (int c = 0; c < 4; ++c) on_[c] = sigma_[c] > 0.0;
  }
  bool any() const { return any_; }

  // Perturbs position, velocity, attitude and rates, x before y before z; `trig` is of the true
  // roll and pitch that y's angles were measured as. Inline in the noisy rollout loop (and the
  // block's refill out of it): a call here would sit between the odometry and the controller and
  // pass the measurement through memory (bench/micro_benchmarks.cc times the noisy batch).
  [[gnu::always_inline]] void apply(Measurement<T>& y, const TiltTrig<T>& trig) {
    if (period_ == kPeriods) refill();
    const int p = period_++;
    const T(&n)[12] = deviates_[p];
    Vec3<T>* channels[4] = {&y.position_m, &y.velocity_m_s, &y.euler_rad, &y.euler_rate_rad_s};
    for (int c = 0; c < 4; ++c) {
      for (int i = 0; i < 3; ++i) {
        T& v = (*channels[c])[i];
        v = select(on_[c], T(v + sigma_[c] * n[3 * c + i]), v);
      }
    }
    // Where the angles moved, the plant's tilt cosine no longer belongs to them: it becomes
    // cos(phi + d) cos(theta + e), by angle addition (cos(phi + d) = cos phi cos d - sin phi sin
    // d) from the plant's sines and cosines and those of the noise, drawn ahead. Five products
    // and two subtractions where two cosines of the noisy angles sat on the path from the
    // plant's state to the controller's thrust. Per lane, so a lane without attitude noise keeps
    // the plant's value whatever its neighbours draw.
    const MaskOf<T>& tilted = on_[2];
    if (y.has_tilt_cosine && quadtune::any(tilted)) {
      T moved_cosine[2];
      for (int i = 0; i < 2; ++i) {
        moved_cosine[i] = trig.cosine[i] * cos_offset_[p][i] - trig.sine[i] * sin_offset_[p][i];
      }
      y.tilt_cosine = select(tilted, T(moved_cosine[0] * moved_cosine[1]), y.tilt_cosine);
    }
  }

 private:
  static constexpr int kPeriods = 8;

  // The next kPeriods periods' deviates, and the sines and cosines of their roll and pitch
  // offsets sigma n. Where every lane draws the same numbers at the same deviation (a tune's
  // candidates on one plant) the offsets are the same in every lane: the kPeriods periods' are
  // then the lanes of one vector, one sincos for all of them; elsewhere one per period. The
  // same bits either way: the kernel works lane by lane, and the broadcast back (T(x) is 0 + x,
  // which would turn a -0 into +0) meets no -0, since the kernel's sine of -0, -0 + (-0 * 0) *
  // tail, is +0.
  [[gnu::noinline]] void refill() {
    period_ = 0;
    for (T(&n)[12] : deviates_) random_.next(n);
    if (!quadtune::any(on_[2])) return;
    if (random_.shared() && uniform_attitude_) {
      using Periods = Lanes<kPeriods>;
      for (int i = 0; i < 2; ++i) {
        Periods offset, sine, cosine;
        for (int p = 0; p < kPeriods; ++p) {
          offset[p] = lane(sigma_[2], 0) * lane(deviates_[p][6 + i], 0);
        }
        math::sincos(offset, sine, cosine);
        for (int p = 0; p < kPeriods; ++p) {
          sin_offset_[p][i] = T(sine[p]);
          cos_offset_[p][i] = T(cosine[p]);
        }
      }
      return;
    }
    for (int p = 0; p < kPeriods; ++p) {
      for (int i = 0; i < 2; ++i) {
        math::sincos(T(sigma_[2] * deviates_[p][6 + i]), sin_offset_[p][i], cos_offset_[p][i]);
      }
    }
  }

  LaneNormals<T> random_;
  T sigma_[4];
  MaskOf<T> on_[4];  // Where sigma_ > 0: the channels a lane perturbs.
  bool any_ = false;
  bool uniform_attitude_ = true;  // Every lane has the same attitude deviation.
  int period_ = kPeriods;         // The next period's index in the block.
  T deviates_[kPeriods][12];
  T sin_offset_[kPeriods][2], cos_offset_[kPeriods][2];  // Of roll and pitch.
};

// The largest double x with sqrt(x) <= limit (limit > 0, finite): since sqrt is correctly
// rounded and monotone, sqrt(e2) > limit exactly where e2 > x (NaN neither), so the failure test
// on the position error needs no square root per step.
inline double largest_square_within(double limit) {
  double x = limit * limit;
  while (std::sqrt(x) > limit) x = std::nextafter(x, 0.0);
  while (std::sqrt(std::nextafter(x, HUGE_VAL)) <= limit) x = std::nextafter(x, HUGE_VAL);
  return x;
}

// Flies kLaneCount<T> rollouts that share model, trajectory, options, CrazyS constants, plant
// kind and controller (Law, which inputs[l]->gains.controller names); inputs[l] and results[l]
// belong to lane l. `trace` is only for a single rollout. kNoisy: some lane has odometry noise.
// A loop of its own for noisy batches, so that the noise inlined there leaves the bare loop's
// code as it is (inlined into one loop for both, it would slow the bare batches).
template <typename T, template <typename> class Flight, template <typename> class Law, bool kNoisy>
void fly_lanes(const RolloutInputs* const* inputs, RolloutResult* results, TraceSink* trace) {
  constexpr int kW = kLaneCount<T>;
  const RolloutInputs& shared = *inputs[0];
  const SimulationOptions& opt = shared.options;
  const FailureLimits& limits = opt.limits;
  const double period = 1.0 / opt.control_rate_hz;
  const long substeps = std::lround(period / opt.plant_step_s);
  const double duration = shared.trajectory.end_time() + opt.hold_s;
  const long control_steps = std::lround(duration * opt.control_rate_hz);
  const double final_window_start =
      opt.hold_s > 0.0 ? shared.trajectory.end_time() : std::max(0.0, duration - 1.0);

  std::array<PlantParams, kW> plant;
  const PlantParams* plant_ptr[kW];
  const Gains* gains_ptr[kW];
  const WindConfig* wind_ptr[kW];
  const OdometryNoise* noise_ptr[kW];
  std::uint64_t gust_seed[kW], noise_seed[kW];
  int delay_steps[kW];
  std::array<LaneState, kW> lanes;
  for (int l = 0; l < kW; ++l) {
    const Scenario& sc = inputs[l]->scenario;
    plant[l] = perturbed_plant(shared.plant_preset(), shared.crazys, sc.mismatch);
    plant_ptr[l] = &plant[l];
    gains_ptr[l] = &inputs[l]->gains;
    wind_ptr[l] = &sc.disturbances.wind;
    noise_ptr[l] = &sc.disturbances.noise;
    // Separate streams, so that a lane's gusts do not depend on whether its neighbours in a
    // batch draw noise.
    gust_seed[l] = derive_seed({sc.seed, kGustStream});
    noise_seed[l] = derive_seed({sc.seed, kNoiseStream});
    delay_steps[l] = sc.disturbances.control_delay_steps;
  }
  GustField<T> gusts(wind_ptr, opt.plant_step_s, gust_seed);
  OdometryNoiseSource<T> noise(noise_ptr, noise_seed);
  if (noise.any() != kNoisy) {
    throw std::logic_error("fly_lanes: kNoisy must say whether some lane has odometry noise");
  }
  CommandDelay<T> delay(delay_steps);

  Flight<T> flight(plant[0], LaneConstants<T>::gather(plant_ptr), opt.plant_step_s,
                   shared.trajectory.sample(0.0).position_m);
  SmcController<T, Law<T>> controller(shared.model, gains_ptr, period);
  MetricsAccumulator<T> metrics(final_window_start, hover_rotor_speed(shared.model),
                                opt.max_commanded_tilt_rad, opt.max_commanded_tilt_peak_rad,
                                opt.max_heading_error_rad);
  const double min_tilt_cosine = std::cos(limits.max_tilt_rad);
  const double max_squared_error = largest_square_within(limits.max_position_error_m);
  const double min_speed = shared.model.min_rotor_speed_rad_s;
  const double max_speed = shared.model.max_rotor_speed_rad_s;

  MaskOf<T> active = uniform_mask<T>(true);
  int active_count = kW;
  auto fail = [&](int l, RolloutStatus status, FailureReason reason, double time, double value,
                  long flown_steps) {
    LaneState& s = lanes[l];
    s.active = false;
    s.status = status;
    s.reason = reason;
    s.failure_time_s = time;
    s.failure_value = value;
    s.flown_steps = flown_steps;
    if constexpr (kW == 1) {
      active = false;
    } else {
      active.set(l, false);
    }
    --active_count;
  };

  QuinticTrajectory::Cursor reference(shared.trajectory);
  T all_at_limit_s = T(0.0);
  T grounded_s = T(0.0);  // Time on the ground while the reference is in the air.
  for (long k = 0; k < control_steps && active_count > 0; ++k) {
    const double t = k * period;
    const MaskOf<T> finite = flight.finite();
    const ReferencePoint ref = reference.sample(t);
    const Measurement<T> truth = flight.measure();
    const Vec3<T> position_error(truth.position_m[0] - ref.position_m[0],
                                 truth.position_m[1] - ref.position_m[1],
                                 truth.position_m[2] - ref.position_m[2]);
    const T squared_error = squared_norm(position_error);
    const T tilt_cosine = flight.tilt_cosine();
    // A vehicle that stays on the ground (never took off, or sat down gently) while the
    // reference flies keeps a bounded error and would pass the other checks.
    const bool reference_airborne = ref.position_m[2] > limits.max_touchdown_height_m;
    const MaskOf<T> sitting = reference_airborne ? flight.on_ground() : uniform_mask<T>(false);
    grounded_s = select(sitting, T(grounded_s + period), T(0.0));
    const MaskOf<T> grounded = grounded_s > kMaxGroundedS;
    const MaskOf<T> failing = active && (!finite || squared_error > max_squared_error ||
                                         tilt_cosine < min_tilt_cosine || grounded);
    for (int l = 0; l < kW && any(failing); ++l) {
      if (!lane(failing, l)) continue;
      if (!lane(finite, l)) {
        fail(l, RolloutStatus::kNonFinite, FailureReason::kNonFinite, t, 0.0, k);
      } else if (lane(squared_error, l) > max_squared_error) {
        fail(l, RolloutStatus::kDiverged, FailureReason::kPositionError, t,
             std::sqrt(lane(squared_error, l)), k);
      } else if (lane(tilt_cosine, l) < min_tilt_cosine) {
        fail(l, RolloutStatus::kDiverged, FailureReason::kTilt, t,
             std::acos(std::clamp(lane(tilt_cosine, l), -1.0, 1.0)), k);
      } else if (lane(grounded, l)) {
        fail(l, RolloutStatus::kDiverged, FailureReason::kLanded, t, ref.position_m[2], k);
      }
    }
    if (active_count == 0) break;

    Measurement<T> seen = truth;
    if constexpr (kNoisy) noise.apply(seen, flight.tilt_trig());
    const ControlOutput<T> out = controller.update(seen, ref);
    const Vec4<T>& command = out.rotor_speed_command;
    const Vec3<T> attitude_error(wrap_angle(T(truth.euler_rad[0] - out.roll_desired_rad)),
                                 wrap_angle(T(truth.euler_rad[1] - out.pitch_desired_rad)),
                                 wrap_angle(T(truth.euler_rad[2] - ref.yaw_rad)));
    const Vec4<T>& rotor_speed = flight.rotor_speed();
    metrics.add(t, position_error, attitude_error, command, rotor_speed, out.saturated,
                out.commanded_tilt_sin2, active);
    if constexpr (kW == 1) {
      if (trace != nullptr) {
        trace->record({t, truth.position_m, truth.euler_rad, truth.velocity_m_s,
                       truth.euler_rate_rad_s, ref.position_m, ref.velocity_m_s,
                       Eigen::Vector3d(out.roll_desired_rad, out.pitch_desired_rad, ref.yaw_rad),
                       out.wrench, command, rotor_speed, out.surface, out.saturated});
      }
    }

    // Runaway: every rotor pinned at a limit for too long.
    MaskOf<T> all_at_limit = uniform_mask<T>(true);
    for (int i = 0; i < 4; ++i) {
      all_at_limit = all_at_limit && (command[i] <= min_speed || command[i] >= max_speed);
    }
    all_at_limit_s = select(all_at_limit, T(all_at_limit_s + period), T(0.0));
    const MaskOf<T> running_away = active && all_at_limit_s > limits.max_all_rotors_at_limit_s;
    for (int l = 0; l < kW && any(running_away); ++l) {
      if (lane(running_away, l)) {
        fail(l, RolloutStatus::kDiverged, FailureReason::kRotorRunaway, t, lane(all_at_limit_s, l),
             k + 1);
      }
    }
    if (active_count == 0) break;

    const Vec4<T> applied = delay.any() ? delay.push(command) : command;
    // A touchdown fails the flight when it is a crash (too fast) or comes where the reference
    // is in the air (the vehicle landed; it would sit there with a bounded error, flying nothing).
    for (long j = 0; j < substeps; ++j) {
      const GroundContact<T> contact = flight.step(applied, gusts.next());
      if (any(contact.touched_down)) {
        const double touchdown_time = t + (j + 1) * opt.plant_step_s;
        const double reference_z = shared.trajectory.sample(touchdown_time).position_m[2];
        for (int l = 0; l < kW; ++l) {
          if (!lanes[l].active || !lane(contact.touched_down, l)) continue;
          if (lane(contact.impact_speed_m_s, l) > limits.max_impact_speed_m_s) {
            fail(l, RolloutStatus::kDiverged, FailureReason::kGroundImpact, touchdown_time,
                 lane(contact.impact_speed_m_s, l), k + 1);
          } else if (reference_z > limits.max_touchdown_height_m) {
            fail(l, RolloutStatus::kDiverged, FailureReason::kLanded, touchdown_time, reference_z,
                 k + 1);
          }
        }
      }
      if constexpr (kW == 1) {
        if (active_count == 0) break;  // A lone rollout stops at its crash.
      }
    }
  }

  for (int l = 0; l < kW; ++l) {
    const LaneState& s = lanes[l];
    RolloutResult& r = results[l];
    r.status = s.status;
    r.reason = s.reason;
    r.failure_time_s = s.failure_time_s;
    r.failure_value = s.failure_value;
    r.flight_duration_s = duration;
    const long flown = s.active ? control_steps : s.flown_steps;
    r.metrics = metrics.finish(l, flown * period);
  }
}

}  // namespace quadtune::detail
