// The bench's phase split replays the flight that fly() flies, and times every phase of it.
#include "bench/phase_split.h"

#include <gtest/gtest.h>

#include "bench/benchmark_flight.h"

namespace quadtune {
namespace {

TEST(PhaseSplit, RecordsTheFlightThatFlyFlies) {
  BenchmarkFlight flight(PlantKind::kCrazyS, BenchNoise::kTypicalOdometry);
  flight.trajectory = QuinticTrajectory({{0, {0, 0, 0}}, {2, {0, 0, 0.5}}, {3, {0.2, 0, 0.5}}});
  // No hold, as in the bench: the final rotor speed is then averaged over the last second.
  const RolloutInputs in = flight.inputs();
  const PhaseTimes t = time_phases(in);
  const RolloutResult alone = fly(in);
  ASSERT_EQ(alone.status, RolloutStatus::kOk);
  EXPECT_EQ(t.flown.rms_position_error_m, alone.metrics.rms_position_error_m);
  EXPECT_EQ(t.flown.rms_attitude_error_rad, alone.metrics.rms_attitude_error_rad);
  EXPECT_EQ(t.flown.chattering_rad_s2, alone.metrics.chattering_rad_s2);
  EXPECT_EQ(t.flown.final_rotor_speed_rad_s, alone.metrics.final_rotor_speed_rad_s);
  EXPECT_EQ(t.flown.flown_time_s, alone.metrics.flown_time_s);
  for (const double ms : {t.plant_ms, t.odometry_ms, t.controller_ms, t.noise_ms, t.metrics_ms}) {
    EXPECT_GT(ms, 0.0);
  }
}

// The lone times can add up to more than the loop, which overlaps them: no negative rest then.
TEST(PhaseSplit, TheRestOfTheLoopIsNeverNegative) {
  PhaseTimes t;
  t.plant_ms = 1.0;
  t.odometry_ms = 0.25;
  t.controller_ms = 0.5;
  t.noise_ms = 0.125;
  t.metrics_ms = 0.125;  // 2 ms in all.
  EXPECT_EQ(loop_rest_ms(t, 2.5), 0.5);
  EXPECT_EQ(phase_line(t, 2.5),
            "plant 1.00, odometry 0.25, controller 0.50, noise 0.12, metrics 0.12, the rest of the "
            "loop 0.50");
  EXPECT_EQ(loop_rest_ms(t, 1.95), 0.0);
  const std::string over = phase_line(t, 1.95);
  EXPECT_EQ(over.find('-'), std::string::npos) << over;
  EXPECT_NE(over.find("together 0.05 ms more than the whole loop"), std::string::npos) << over;
}

}  // namespace
}  // namespace quadtune
