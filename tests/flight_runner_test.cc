// How a batch is cut into lane groups and blocks for workers, and that the cut changes no bit.
#include "tuner/flight_runner.h"

#include <filesystem>
#include <vector>

#include <gtest/gtest.h>

#include "sim/disturbances.h"

namespace quadtune {
namespace {

using Bounds = std::vector<std::size_t>;

TEST(LaneGroupWidth, FullGroupsWhileTheyKeepEveryWorkerBusy) {
  EXPECT_EQ(lane_group_width(128, 2), kBatchWidth);  // A CMA-ES population on 8 plants.
  EXPECT_EQ(lane_group_width(8, 1), kBatchWidth);
  EXPECT_EQ(lane_group_width(2 * kBatchWidth, 2), kBatchWidth);
  // Half-width groups would leave some worker two: longer than one full group.
  EXPECT_EQ(lane_group_width(2 * kBatchWidth, 3), kBatchWidth);
}

TEST(LaneGroupWidth, AFewFlightsAreSpreadOverIdleWorkers) {
  // One candidate on 8 plants (a sequential optimiser's step) on 2 workers: 4 + 4.
  EXPECT_EQ(lane_group_width(8, 2), 4u);
  EXPECT_EQ(lane_group_width(8, 3), 4u);
  // As many workers as flights: each flies one alone, the quickest way to fly it.
  EXPECT_EQ(lane_group_width(8, 8), 1u);
  EXPECT_EQ(lane_group_width(3, 3), 1u);
  EXPECT_EQ(lane_group_width(2, 64), 1u);
}

TEST(BlockBounds, ASmallBatchGivesEveryRankAShare) {
  EXPECT_EQ(block_bounds(8, 2, 1), (Bounds{0, 4, 8}));
  EXPECT_EQ(block_bounds(8, 2, 2), (Bounds{0, 4, 8}));
  EXPECT_EQ(block_bounds(3, 3, 1), (Bounds{0, 1, 2, 3}));
  EXPECT_EQ(block_bounds(8, 1, 2), (Bounds{0, 8}));
  // Two groups of four on three ranks: rank 0, which also runs the optimiser, gets none.
  EXPECT_EQ(block_bounds(8, 3, 1), (Bounds{0, 0, 4, 8}));
}

TEST(BlockBounds, UnevenSplitsStayWithinOneGroup) {
  for (int parts : {2, 3, 5}) {
    for (std::size_t count : {1u, 7u, 48u, 128u, 129u, 250u}) {
      const Bounds b = block_bounds(count, parts, 1);
      const std::size_t width = lane_group_width(count, parts);
      ASSERT_EQ(b.size(), static_cast<std::size_t>(parts) + 1);
      EXPECT_EQ(b.front(), 0u);
      EXPECT_EQ(b.back(), count);
      std::size_t fewest = count, most = 0;
      for (int p = 0; p < parts; ++p) {
        ASSERT_LE(b[p], b[p + 1]);
        if (b[p + 1] < count) {
          EXPECT_EQ(b[p + 1] % width, 0u) << "a block ends inside a group";
        }
        const std::size_t groups = (b[p + 1] - b[p] + width - 1) / width;
        fewest = std::min(fewest, groups);
        most = std::max(most, groups);
      }
      EXPECT_LE(most - fewest, 1u) << count << " flights on " << parts;
    }
  }
}

// One candidate on eight plants with noise, one plant too weak to fly: on 2 threads, split into
// narrow groups, every flight as it flies alone.
TEST(FlyHere, ASplitBatchGivesTheBitsOfLoneFlights) {
  const VehicleParams model = crazyflie2();
  const QuinticTrajectory trajectory({{0, {0, 0, 0}}, {3, {0, 0, 1}}, {6, {0.4, 0.2, 1}}});
  SimulationOptions options;
  options.hold_s = 1.0;
  const Gains gains = published_gains();
  std::vector<Scenario> scenarios(8);
  for (int i = 0; i < 8; ++i) {
    scenarios[i].plant = PlantKind::kCrazyS;
    scenarios[i].seed = 300 + i;
    scenarios[i].disturbances.noise = crazyflie_sensor_noise();
    scenarios[i].mismatch.mass_scale = 0.9 + 0.03 * i;
  }
  scenarios[5].mismatch.thrust_coefficient_scale = 0.6;  // Cannot hold itself up.
  std::vector<RolloutInputs> inputs;
  for (const Scenario& s : scenarios) inputs.push_back({model, gains, trajectory, s, options});
  std::vector<const RolloutInputs*> pointers;
  for (const RolloutInputs& in : inputs) pointers.push_back(&in);

  ASSERT_LT(lane_group_width(8, 2), 8u);  // The case under test: the batch is split.
  for (int threads : {1, 2, 3}) {
    std::vector<RolloutResult> results(8);
    fly_here(pointers.data(), pointers.size(), results.data(), threads);
    for (int i = 0; i < 8; ++i) {
      const RolloutResult alone = fly(inputs[i]);
      EXPECT_EQ(results[i].status, alone.status) << i;
      EXPECT_EQ(results[i].failure_time_s, alone.failure_time_s) << i;
      EXPECT_EQ(results[i].metrics.rms_position_error_m, alone.metrics.rms_position_error_m) << i;
      EXPECT_EQ(results[i].metrics.control_effort_rad_s, alone.metrics.control_effort_rad_s) << i;
      EXPECT_EQ(results[i].metrics.chattering_rad_s2, alone.metrics.chattering_rad_s2) << i;
    }
    EXPECT_NE(results[5].status, RolloutStatus::kOk);
    EXPECT_EQ(results[0].status, RolloutStatus::kOk);
  }
}

// The threads of this process now (its entries in /proc/self/task).
long process_threads() {
  long n = 0;
  for (const auto& entry : std::filesystem::directory_iterator("/proc/self/task")) {
    (void)entry;
    ++n;
  }
  return n;
}

// A batch that cannot fill the threads does not pay for them: one lane group flies on the calling
// thread, and OpenMP starts no thread to wait beside it (a sequential optimiser's one candidate on
// one plant). Two groups on two threads do start the second, so the count sees threads.
TEST(FlyHere, ABatchOfOneGroupStartsNoThread) {
  if (process_threads() != 1) GTEST_SKIP() << "this process runs threads already";
  const VehicleParams model = crazyflie2();
  const QuinticTrajectory trajectory({{0, {0, 0, 0}}, {1, {0, 0, 0.5}}});
  SimulationOptions options;
  options.hold_s = 0.5;
  Scenario scenario;
  scenario.plant = PlantKind::kDesign;
  const RolloutInputs in{model, published_gains(), trajectory, scenario, options};
  std::vector<const RolloutInputs*> two = {&in, &in};
  std::vector<RolloutResult> results(2);
  fly_here(two.data(), 1, results.data(), 2);
  EXPECT_EQ(process_threads(), 1);
  EXPECT_EQ(results[0].metrics.rms_position_error_m, fly(in).metrics.rms_position_error_m);
  ASSERT_EQ(lane_group_width(2, 2), 1u);  // Two flights on two threads: two groups.
  fly_here(two.data(), 2, results.data(), 2);
  EXPECT_EQ(process_threads(), 2);
  EXPECT_EQ(results[1].metrics.rms_position_error_m, results[0].metrics.rms_position_error_m);
}

}  // namespace
}  // namespace quadtune
