// Rollouts flown in lanes give exactly what each gives flown alone.
#include <cmath>
#include <cstdint>
#include <vector>

#include <gtest/gtest.h>

#include "sim/disturbances.h"
#include "sim/flight_loop.h"
#include "sim/rollout.h"

namespace quadtune {
namespace {

void expect_identical(const RolloutResult& a, const RolloutResult& b, int i) {
  EXPECT_EQ(a.status, b.status) << "flight " << i;
  EXPECT_EQ(a.reason, b.reason) << "flight " << i;
  EXPECT_EQ(a.failure_time_s, b.failure_time_s) << "flight " << i;
  EXPECT_EQ(a.failure_value, b.failure_value) << "flight " << i;
  const Metrics &m = a.metrics, &n = b.metrics;
  EXPECT_EQ(m.flown_time_s, n.flown_time_s) << "flight " << i;
  EXPECT_EQ(m.rms_position_error_m, n.rms_position_error_m) << "flight " << i;
  EXPECT_EQ(m.max_position_error_m, n.max_position_error_m) << "flight " << i;
  EXPECT_EQ(m.rms_axis_error_m, n.rms_axis_error_m) << "flight " << i;
  EXPECT_EQ(m.rms_attitude_error_rad, n.rms_attitude_error_rad) << "flight " << i;
  EXPECT_EQ(m.rms_yaw_error_rad, n.rms_yaw_error_rad) << "flight " << i;
  EXPECT_EQ(m.saturation_fraction, n.saturation_fraction) << "flight " << i;
  EXPECT_EQ(m.peak_rotor_speed_rad_s, n.peak_rotor_speed_rad_s) << "flight " << i;
  EXPECT_EQ(m.final_rotor_speed_rad_s, n.final_rotor_speed_rad_s) << "flight " << i;
  EXPECT_EQ(m.chattering_rad_s2, n.chattering_rad_s2) << "flight " << i;
  EXPECT_EQ(m.control_effort_rad_s, n.control_effort_rad_s) << "flight " << i;
  EXPECT_EQ(m.commanded_tilt_p99_deg, n.commanded_tilt_p99_deg) << "flight " << i;
  EXPECT_EQ(m.commanded_tilt_max_deg, n.commanded_tilt_max_deg) << "flight " << i;
  EXPECT_EQ(m.commanded_tilt_over_limit_fraction, n.commanded_tilt_over_limit_fraction)
      << "flight " << i;
  EXPECT_EQ(m.commanded_tilt_over_peak_fraction, n.commanded_tilt_over_peak_fraction)
      << "flight " << i;
}

// Seven flights that differ in every per-lane respect: gains, mismatch, wind, gusts, noise,
// delay and seed; some fail early, so lanes drop out while the others fly on. `turning`: the
// reference also turns (the yaw law's reference terms and the heading-frame outer loop).
// `crazys`: the rigid-body plant's constants.
void check_plant(PlantKind plant, bool turning = false, const CrazySExtras& crazys = {}) {
  const VehicleParams model = crazyflie2();
  const QuinticTrajectory trajectory({{0, {0, 0, 0}},
                                      {3, {0, 0, 1}, turning ? 0.8 : 0.0},
                                      {8, {0.6, -0.3, 1}, turning ? -1.5 : 0.0}});
  SimulationOptions options;
  options.hold_s = 1.0;
  std::vector<Gains> gains(7, published_gains());
  std::vector<Scenario> scenarios(7);
  for (int i = 0; i < 7; ++i) {
    scenarios[i].plant = plant;
    scenarios[i].seed = 100 + i;
    gains[i].kd = 1.0 + 0.9 * i;
    gains[i].k[1] = 60.0 + 15.0 * i;
  }
  gains[1].kd = 0.05;  // Diverges on the design model.
  scenarios[2].mismatch = {1.15, 0.9, 1.05, 0.95, 1.4};
  scenarios[3].disturbances.wind.mean_m_s = {0.05, -0.03, 0.0};
  scenarios[3].disturbances.wind.gust_intensity_m_s = 0.02;
  scenarios[4].disturbances.noise = {0.001, 0.005, 0.002, 0.01};
  scenarios[5].disturbances.control_delay_steps = 3;
  scenarios[6].mismatch.thrust_coefficient_scale = 0.6;  // Cannot hold itself up.
  std::vector<RolloutInputs> inputs;
  for (int i = 0; i < 7; ++i)
    inputs.push_back({model, gains[i], trajectory, scenarios[i], options, crazys});
  std::vector<const RolloutInputs*> pointers;
  for (const RolloutInputs& in : inputs) pointers.push_back(&in);

  std::vector<RolloutResult> alone, batch(7);
  for (const RolloutInputs& in : inputs) alone.push_back(fly(in));
  fly_batch(pointers.data(), pointers.size(), batch.data());
  int failed = 0;
  for (int i = 0; i < 7; ++i) {
    expect_identical(batch[i], alone[i], i);
    failed += batch[i].status != RolloutStatus::kOk;
  }
  EXPECT_GE(failed, 1);  // The batch did lose lanes on the way.
  EXPECT_LT(failed, 7);
  // Short groups, as a batch split over workers has them (tuner/flight_runner.h): every count
  // from every start, so each flight flies in a narrow group (kNarrowBatchWidth lanes, padded)
  // and next to the failing ones.
  for (std::size_t first = 0; first < 7; ++first) {
    for (std::size_t count = 2; first + count <= 7 && count <= kNarrowBatchWidth; ++count) {
      fly_batch(pointers.data() + first, count, batch.data());
      for (std::size_t i = 0; i < count; ++i) {
        expect_identical(batch[i], alone[first + i], static_cast<int>(first + i));
      }
    }
  }
}

TEST(BatchRollout, CrazySLanesMatchLoneFlights) { check_plant(PlantKind::kCrazyS); }
TEST(BatchRollout, DesignLanesMatchLoneFlights) { check_plant(PlantKind::kDesign); }
TEST(BatchRollout, CrazySLanesMatchLoneFlightsOnATurningTrajectory) {
  check_plant(PlantKind::kCrazyS, true);
}
// RotorPy's inflow drag (k_z) on: its terms in the lanes are those of the lone flights, and
// they change the flights (so the lanes did fly them).
TEST(BatchRollout, CrazySLanesWithInflowDragMatchLoneFlights) {
  CrazySExtras inflow;
  inflow.inflow_drag_coefficient = 7.553e-7;
  check_plant(PlantKind::kCrazyS, true, inflow);
  const VehicleParams model = crazyflie2();
  const QuinticTrajectory trajectory({{0, {0, 0, 0}}, {3, {0, 0, 1}}, {8, {0.6, -0.3, 1}}});
  SimulationOptions options;
  options.hold_s = 1.0;
  const Gains gains = published_gains();
  const Scenario scenario;
  const RolloutResult with = fly({model, gains, trajectory, scenario, options, inflow});
  const RolloutResult without = fly({model, gains, trajectory, scenario, options, CrazySExtras{}});
  EXPECT_NE(with.metrics.rms_position_error_m, without.metrics.rms_position_error_m);
  EXPECT_NE(with.metrics.rms_axis_error_m[2], without.metrics.rms_axis_error_m[2]);
}
TEST(BatchRollout, DesignLanesMatchLoneFlightsOnATurningTrajectory) {
  check_plant(PlantKind::kDesign, true);
}

// A tune's candidates on one scenario: every lane has the same seed, so the lanes share one
// noise stream (LaneNormals), in full and in short groups alike; one candidate diverges.
TEST(BatchRollout, LanesSharingANoiseSeedMatchLoneFlightsInShortGroups) {
  const VehicleParams model = crazyflie2();
  const QuinticTrajectory trajectory({{0, {0, 0, 0}}, {3, {0, 0, 1}}, {8, {0.6, -0.3, 1}}});
  SimulationOptions options;
  options.hold_s = 1.0;
  Scenario scenario;
  scenario.plant = PlantKind::kDesign;
  scenario.seed = 77;
  scenario.disturbances.noise = crazyflie_sensor_noise();
  std::vector<Gains> gains(kBatchWidth, published_gains());
  for (std::size_t i = 0; i < gains.size(); ++i) {
    gains[i].kd = 5.0;  // The published kd diverges on the design plant.
    gains[i].k[1] = 60.0 + 15.0 * i;
  }
  gains[2].kp = 200.0;  // Diverges early.
  std::vector<RolloutInputs> inputs;
  for (const Gains& g : gains) inputs.push_back({model, g, trajectory, scenario, options});
  std::vector<const RolloutInputs*> pointers;
  for (const RolloutInputs& in : inputs) pointers.push_back(&in);
  std::vector<RolloutResult> alone;
  for (const RolloutInputs& in : inputs) alone.push_back(fly(in));
  EXPECT_NE(alone[2].status, RolloutStatus::kOk);
  EXPECT_EQ(alone[0].status, RolloutStatus::kOk);
  std::vector<RolloutResult> batch(inputs.size());
  for (std::size_t count : {std::size_t{2}, std::size_t{3}, kNarrowBatchWidth, kBatchWidth}) {
    fly_batch(pointers.data(), count, batch.data());
    for (std::size_t i = 0; i < count; ++i)
      expect_identical(batch[i], alone[i], static_cast<int>(i));
  }
}

// The delay line itself, against its definition: after k pushes, lane l gets the command of push
// max(0, k - delay_l), so the first command until one is delay_l periods old. Every lane its own
// delay (the longest allowed among them), all lanes one delay, and a lone flight's line.
TEST(CommandDelay, EachLaneGetsTheCommandOfItsDelayAgo) {
  using T = Lanes<static_cast<int>(kBatchWidth)>;
  constexpr int kW = kLaneCount<T>;
  const int mixed[8] = {0, 1, 2, kMaxControlDelaySteps, 5, 0, 3, 1};
  const int shared[8] = {4, 4, 4, 4, 4, 4, 4, 4};
  auto command = [](long k, int i, int l) { return 1000.0 * static_cast<double>(k) + 10 * i + l; };
  for (const int* delays : {mixed, shared}) {
    detail::CommandDelay<T> line(delays);
    EXPECT_TRUE(line.any());
    for (long k = 0; k < 3 * kMaxControlDelaySteps; ++k) {
      Vec4<T> c;
      for (int i = 0; i < 4; ++i) {
        for (int l = 0; l < kW; ++l) lane(c[i], l) = command(k, i, l);
      }
      const Vec4<T> late = line.push(c);
      for (int i = 0; i < 4; ++i) {
        for (int l = 0; l < kW; ++l) {
          ASSERT_EQ(lane(late[i], l), command(std::max<long>(0, k - delays[l]), i, l))
              << "push " << k << ", rotor " << i << ", lane " << l << ", delay " << delays[l];
        }
      }
    }
  }
  const int one = 2;
  detail::CommandDelay<double> lone(&one);
  for (long k = 0; k < 10; ++k) {
    const Eigen::Vector4d late = lone.push(Eigen::Vector4d::Constant(static_cast<double>(k)));
    EXPECT_EQ(late[0], static_cast<double>(std::max<long>(0, k - one))) << "push " << k;
  }
  const int none[8] = {};
  EXPECT_FALSE(detail::CommandDelay<T>(none).any());
}

// The odometry noise moves the tilt cosine with the angles: by angle addition from the plant's
// sines and cosines (sim/flight_loop.h), within a few ulps of the cosines of the noisy angles
// themselves (given exact sines and cosines of the true angles). Three ways to the sines and
// cosines of the noise: lanes that share a seed and a deviation (one vector over the drawn-ahead
// periods), a shared seed at deviations that differ (per lane), and a seed each; the first two
// agree bit for bit where their deviations do. A lane without attitude noise keeps the plant's
// value. Twenty periods: past two refills.
TEST(OdometryNoise, TheTiltCosineIsThatOfTheNoisyAngles) {
  using T = Lanes<static_cast<int>(kBatchWidth)>;
  constexpr int kW = kLaneCount<T>;
  struct Case {
    const char* name;
    bool shared_seed;
    bool uniform;
  };
  const Case cases[] = {{"shared seed, one deviation", true, true},
                        {"shared seed, deviations of their own", true, false},
                        {"a seed each", false, false}};
  std::vector<std::vector<double>> tilts(3);  // Per case: period-major, then lane.
  for (int c = 0; c < 3; ++c) {
    const Case& k = cases[c];
    SCOPED_TRACE(k.name);
    OdometryNoise noise[kW];
    const OdometryNoise* pointers[kW];
    std::uint64_t seeds[kW];
    for (int l = 0; l < kW; ++l) {
      noise[l] = crazyflie_sensor_noise();
      noise[l].attitude_rad = 0.05;  // Large enough for the cosines to move many ulps.
      if (!k.uniform && l % 2 == 1) noise[l].attitude_rad = l == 1 ? 0.0 : 0.02 * l;
      pointers[l] = &noise[l];
      seeds[l] = k.shared_seed ? 7 : 7 + l;
    }
    detail::OdometryNoiseSource<T> source(pointers, seeds);
    Measurement<T> truth;
    truth.position_m = truth.velocity_m_s = truth.euler_rad = truth.euler_rate_rad_s =
        Vec3<T>::Constant(T(0.0));
    TiltTrig<T> trig;
    for (int l = 0; l < kW; ++l) {
      const double roll = 0.1 * l - 0.3, pitch = 0.25 - 0.07 * l;
      lane(truth.euler_rad[0], l) = roll;
      lane(truth.euler_rad[1], l) = pitch;
      lane(trig.sine[0], l) = std::sin(roll);
      lane(trig.cosine[0], l) = std::cos(roll);
      lane(trig.sine[1], l) = std::sin(pitch);
      lane(trig.cosine[1], l) = std::cos(pitch);
      lane(truth.tilt_cosine, l) = std::cos(roll) * std::cos(pitch);
    }
    truth.has_tilt_cosine = true;
    for (int period = 0; period < 20; ++period) {
      Measurement<T> y = truth;
      source.apply(y, trig);
      for (int l = 0; l < kW; ++l) {
        const double tilt = lane(y.tilt_cosine, l);
        tilts[c].push_back(tilt);
        if (noise[l].attitude_rad == 0.0) {
          EXPECT_EQ(tilt, lane(truth.tilt_cosine, l)) << "period " << period << ", lane " << l;
          continue;
        }
        const double roll = lane(y.euler_rad[0], l), pitch = lane(y.euler_rad[1], l);
        ASSERT_NE(roll, lane(truth.euler_rad[0], l)) << "the noise reached the angles";
        EXPECT_NEAR(tilt, std::cos(roll) * std::cos(pitch), 4e-16)
            << "period " << period << ", lane " << l;
        EXPECT_GT(std::abs(tilt - lane(truth.tilt_cosine, l)), 1e-6) << "and moved the tilt";
      }
    }
  }
  for (std::size_t i = 0; i < tilts[0].size(); i += 2) {
    EXPECT_EQ(tilts[0][i], tilts[1][i]) << "period " << i / kW << ", lane " << i % kW;
  }
}

// Lanes that share a noise seed but not its attitude deviation take the per-lane sines and
// cosines of the noise (sim/flight_loop.h), a lone flight the packed ones: both give the same
// bits.
TEST(BatchRollout, LanesSharingANoiseSeedAtDeviationsOfTheirOwnMatchLoneFlights) {
  const VehicleParams model = crazyflie2();
  const QuinticTrajectory trajectory({{0, {0, 0, 0}}, {3, {0, 0, 1}}, {8, {0.6, -0.3, 1}}});
  SimulationOptions options;
  options.hold_s = 1.0;
  Gains gains = published_gains();
  gains.kd = 2.8;  // The published kd loses this path's corner.
  gains.k[1] = 90.0;
  std::vector<Scenario> scenarios(kBatchWidth);  // RolloutInputs refers to them and the gains.
  std::vector<RolloutInputs> inputs;
  for (std::size_t i = 0; i < scenarios.size(); ++i) {
    scenarios[i].seed = 91;
    scenarios[i].disturbances.noise = crazyflie_sensor_noise();
    scenarios[i].disturbances.noise.attitude_rad = 0.001 * static_cast<double>(i + 1);
    inputs.push_back({model, gains, trajectory, scenarios[i], options});
  }
  std::vector<const RolloutInputs*> pointers;
  for (const RolloutInputs& in : inputs) pointers.push_back(&in);
  std::vector<RolloutResult> batch(inputs.size());
  fly_batch(pointers.data(), pointers.size(), batch.data());
  for (std::size_t i = 0; i < inputs.size(); ++i) {
    expect_identical(batch[i], fly(inputs[i]), static_cast<int>(i));
  }
  EXPECT_EQ(batch[0].status, RolloutStatus::kOk);  // The whole flight.
  EXPECT_NE(batch[0].metrics.rms_attitude_error_rad, batch[1].metrics.rms_attitude_error_rad);
}

// The command delay line is one ring of lane vectors (sim/flight_loop.h): lanes that share a
// delay (a tune's candidates on one plant) move whole vectors, lanes of different delays read
// their own slots. Both match lone flights, the delay longer than the first commands' wait
// included, on a path long enough for every lane to lean on the late commands.
TEST(BatchRollout, DelayedCommandsMatchLoneFlightsWhetherLanesShareTheDelayOrNot) {
  const VehicleParams model = crazyflie2();
  const QuinticTrajectory trajectory({{0, {0, 0, 0}}, {3, {0, 0, 1}}, {6, {0.6, -0.3, 1}}});
  SimulationOptions options;
  options.hold_s = 0.5;
  std::vector<Gains> gains(kBatchWidth, published_gains());
  for (std::size_t i = 0; i < gains.size(); ++i) gains[i].k[1] = 60.0 + 15.0 * i;
  for (const bool shared : {true, false}) {
    std::vector<Scenario> scenarios(gains.size());  // RolloutInputs refers to them.
    std::vector<RolloutInputs> inputs;
    for (std::size_t i = 0; i < gains.size(); ++i) {
      scenarios[i].disturbances.control_delay_steps = shared ? 2 : static_cast<int>(i % 4) * 3;
      inputs.push_back({model, gains[i], trajectory, scenarios[i], options});
    }
    std::vector<const RolloutInputs*> pointers;
    for (const RolloutInputs& in : inputs) pointers.push_back(&in);
    std::vector<RolloutResult> batch(inputs.size());
    fly_batch(pointers.data(), pointers.size(), batch.data());
    for (std::size_t i = 0; i < inputs.size(); ++i) {
      SCOPED_TRACE(shared ? "one delay" : "delays of 0, 3, 6 and 9 periods");
      expect_identical(batch[i], fly(inputs[i]), static_cast<int>(i));
      Scenario undelayed = inputs[i].scenario;
      undelayed.disturbances.control_delay_steps = 0;
      const RolloutInputs prompt{model, gains[i], trajectory, undelayed, options};
      if (inputs[i].scenario.disturbances.control_delay_steps > 0) {
        // The delay reached the flight: it tracks differently from the undelayed one.
        EXPECT_NE(batch[i].metrics.rms_position_error_m, fly(prompt).metrics.rms_position_error_m)
            << "flight " << i;
      }
    }
  }
}

TEST(BatchRollout, MixedPlantsAreSplitCorrectly) {
  const VehicleParams model = crazyflie2();
  const QuinticTrajectory trajectory({{0, {0, 0, 0}}, {2, {0, 0, 0.5}}});
  const SimulationOptions options;
  Gains gains = published_gains();
  gains.kd = 5.0;
  Scenario design, crazys;
  design.plant = PlantKind::kDesign;
  std::vector<RolloutInputs> inputs = {{model, gains, trajectory, crazys, options},
                                       {model, gains, trajectory, design, options},
                                       {model, gains, trajectory, crazys, options}};
  std::vector<const RolloutInputs*> pointers = {&inputs[0], &inputs[1], &inputs[2]};
  std::vector<RolloutResult> batch(3);
  fly_batch(pointers.data(), 3, batch.data());
  for (int i = 0; i < 3; ++i) expect_identical(batch[i], fly(inputs[i]), i);
}

}  // namespace
}  // namespace quadtune
