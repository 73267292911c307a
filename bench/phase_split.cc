#include "bench/phase_split.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <vector>

#include <fmt/format.h>

#include "sim/crazys_plant.h"
#include "sim/flight_loop.h"

namespace quadtune {

namespace {

using Clock = std::chrono::steady_clock;

// Keeps the compiler from dropping a computation whose result is not used.
template <typename V>
void keep(const V& value) {
  asm volatile("" : : "g"(&value) : "memory");
}

double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

template <typename T>
PhaseTimes split(const RolloutInputs& in) {
  constexpr int kW = kLaneCount<T>;
  constexpr long kChunk = 200;  // Control steps: what one chunk records stays in L2.
  const SimulationOptions& opt = in.options;
  const double period = 1.0 / opt.control_rate_hz;
  const long substeps = std::lround(period / opt.plant_step_s);
  const double duration = in.trajectory.end_time() + opt.hold_s;
  const long control_steps = std::lround(duration * opt.control_rate_hz);

  // The pieces of detail::fly_lanes, for kW copies of the flight.
  const PlantParams plant_params = perturbed_plant(in.model, in.crazys, in.scenario.mismatch);
  const Gains* gains[kW];
  const OdometryNoise* noise_config[kW];
  std::uint64_t noise_seed[kW];
  for (int l = 0; l < kW; ++l) {
    gains[l] = &in.gains;
    noise_config[l] = &in.scenario.disturbances.noise;
    noise_seed[l] = derive_seed({in.scenario.seed, detail::kNoiseStream});
  }
  const CrazySPlant<T> plant(plant_params, opt.plant_step_s);
  CrazySState<T> state = CrazySPlant<T>::initial_state(in.trajectory.sample(0.0).position_m);
  CrazySOdometry<T> odometry;
  SmcController<T> controller(in.model, gains, 1.0 / opt.control_rate_hz);
  detail::OdometryNoiseSource<T> noise(noise_config, noise_seed);
  const double final_window_start =
      opt.hold_s > 0.0 ? in.trajectory.end_time() : std::max(0.0, duration - 1.0);
  MetricsAccumulator<T> metrics(final_window_start, hover_rotor_speed(in.model),
                                opt.max_commanded_tilt_rad, opt.max_commanded_tilt_peak_rad,
                                opt.max_heading_error_rad);
  const MaskOf<T> active = uniform_mask<T>(true);
  const Vec3<T> wind = Vec3<T>::Constant(T(0.0));

  std::vector<CrazySState<T>> states(kChunk);
  std::vector<ReferencePoint> refs(kChunk);
  std::vector<Measurement<T>> truths(kChunk), seens(kChunk);
  std::vector<TiltTrig<T>> trigs(kChunk);
  std::vector<ControlOutput<T>> outs(kChunk);
  std::vector<Vec3<T>> position_errors(kChunk);
  std::vector<Vec4<T>> rotor_speeds(kChunk);
  auto attitude_error = [](const Measurement<T>& truth, const ControlOutput<T>& out) {
    return Vec3<T>(wrap_angle(T(truth.euler_rad[0] - out.roll_desired_rad)),
                   wrap_angle(T(truth.euler_rad[1] - out.pitch_desired_rad)),
                   wrap_angle(truth.euler_rad[2]));
  };

  PhaseTimes s;  // Seconds for the whole batch until the end.
  for (long k0 = 0; k0 < control_steps; k0 += kChunk) {
    const long n = std::min(kChunk, control_steps - k0);
    const CrazySState<T> state0 = state;
    const CrazySOdometry<T> odometry0 = odometry;
    const SmcController<T> controller0 = controller;
    const detail::OdometryNoiseSource<T> noise0 = noise;
    const MetricsAccumulator<T> metrics0 = metrics;
    // The flight, recording each phase's inputs.
    for (long j = 0; j < n; ++j) {
      const double t = (k0 + j) * period;
      refs[j] = in.trajectory.sample(t);
      states[j] = state;
      truths[j] = odometry.measure(state);
      trigs[j] = odometry.tilt_trig();
      seens[j] = truths[j];
      if (noise.any()) noise.apply(seens[j], trigs[j]);
      outs[j] = controller.update(seens[j], refs[j]);
      for (int i = 0; i < 3; ++i) {
        position_errors[j][i] = truths[j].position_m[i] - refs[j].position_m[i];
      }
      rotor_speeds[j] = state.rotor_speed_rad_s;
      metrics.add(t, position_errors[j], attitude_error(truths[j], outs[j]),
                  outs[j].rotor_speed_command, rotor_speeds[j], outs[j].saturated,
                  outs[j].commanded_tilt_sin2, active);
      for (long i = 0; i < substeps; ++i) plant.step(state, outs[j].rotor_speed_command, wind);
    }
    // Each phase alone over the same chunk.
    Clock::time_point start = Clock::now();
    CrazySState<T> replayed = state0;
    for (long j = 0; j < n; ++j) {
      for (long i = 0; i < substeps; ++i) plant.step(replayed, outs[j].rotor_speed_command, wind);
    }
    keep(replayed);
    s.plant_ms += seconds_since(start);

    start = Clock::now();
    CrazySOdometry<T> odometry_replay = odometry0;
    for (long j = 0; j < n; ++j) keep(odometry_replay.measure(states[j]));
    s.odometry_ms += seconds_since(start);

    start = Clock::now();
    detail::OdometryNoiseSource<T> noise_replay = noise0;
    for (long j = 0; j < n; ++j) {
      Measurement<T> m = truths[j];
      noise_replay.apply(m, trigs[j]);
      keep(m);
    }
    if (noise.any()) s.noise_ms += seconds_since(start);

    start = Clock::now();
    SmcController<T> controller_replay = controller0;
    for (long j = 0; j < n; ++j) keep(controller_replay.update(seens[j], refs[j]));
    s.controller_ms += seconds_since(start);

    start = Clock::now();
    MetricsAccumulator<T> metrics_replay = metrics0;
    for (long j = 0; j < n; ++j) {
      metrics_replay.add((k0 + j) * period, position_errors[j], attitude_error(truths[j], outs[j]),
                         outs[j].rotor_speed_command, rotor_speeds[j], outs[j].saturated,
                         outs[j].commanded_tilt_sin2, active);
    }
    keep(metrics_replay);
    s.metrics_ms += seconds_since(start);
  }
  // Per rollout, in milliseconds.
  const double scale = 1e3 / kW;
  return {s.plant_ms * scale, s.odometry_ms * scale, s.controller_ms * scale,
          s.noise_ms * scale, s.metrics_ms * scale,  metrics.finish(0, control_steps * period)};
}

}  // namespace

PhaseTimes time_phases(const RolloutInputs& flight) { return split<Lanes<kBatchWidth>>(flight); }

double phase_sum_ms(const PhaseTimes& t) {
  return t.plant_ms + t.odometry_ms + t.controller_ms + t.noise_ms + t.metrics_ms;
}

double loop_rest_ms(const PhaseTimes& t, double rollout_ms) {
  return std::max(0.0, rollout_ms - phase_sum_ms(t));
}

std::string phase_line(const PhaseTimes& t, double rollout_ms) {
  const std::string phases =
      fmt::format("plant {:.2f}, odometry {:.2f}, controller {:.2f}, noise {:.2f}, metrics {:.2f}",
                  t.plant_ms, t.odometry_ms, t.controller_ms, t.noise_ms, t.metrics_ms);
  const double over = phase_sum_ms(t) - rollout_ms;
  if (over <= 0.0) return fmt::format("{}, the rest of the loop {:.2f}", phases, -over);
  return fmt::format("{}; together {:.2f} ms more than the whole loop, which overlaps them", phases,
                     over);
}

}  // namespace quadtune
