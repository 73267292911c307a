// The simulator's design-plant flight against bench/reference_design_flight.cc, a straightforward
// implementation written apart from sim/ and core/ (plain doubles, libm's trigonometry, one
// function): both must fly the same flight. They differ only in rounding (the simulator's own
// sine and cosine, its shared RK4-stage trigonometry), so the metrics agree to far below the
// millimetre the flight tracks to.
#include <gtest/gtest.h>

#include "bench/reference_design_flight.h"
#include "sim/rollout.h"

namespace quadtune {
namespace {

RolloutResult fly_design(double kd, double hold_s) {
  Gains gains = published_gains();
  gains.kd = kd;
  Scenario scenario;
  scenario.plant = PlantKind::kDesign;
  SimulationOptions options;
  options.hold_s = hold_s;
  return fly({crazyflie2(), gains, default_trajectory(), scenario, options});
}

class AgainstReference : public ::testing::TestWithParam<double> {};

TEST_P(AgainstReference, SameFlightAsTheStraightforwardImplementation) {
  const double kd = GetParam();
  const reference::FlightSummary expected = reference::fly_design(kd, 5.0);
  const RolloutResult r = fly_design(kd, 5.0);
  ASSERT_EQ(r.status, RolloutStatus::kOk);
  EXPECT_EQ(expected.steps, 70000);
  EXPECT_NEAR(r.metrics.rms_position_error_m, expected.rms_position_error_m,
              1e-9 * expected.rms_position_error_m + 1e-12);
  EXPECT_NEAR(r.metrics.max_position_error_m, expected.max_position_error_m,
              1e-9 * expected.max_position_error_m + 1e-12);
  std::printf("kd %g: rms %.12g m (reference %.12g), max %.12g m (reference %.12g)\n", kd,
              r.metrics.rms_position_error_m, expected.rms_position_error_m,
              r.metrics.max_position_error_m, expected.max_position_error_m);
}

// kd = 5 is the reference sheet's gain that tracks the design model; 3 and 8 around it.
INSTANTIATE_TEST_SUITE_P(Kd, AgainstReference, ::testing::Values(3.0, 5.0, 8.0));

}  // namespace
}  // namespace quadtune
