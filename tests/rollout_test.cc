// Whole flights: the regression on the published gain set, the cross-check of the two plants,
// determinism and the failure statuses.
#include "sim/rollout.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "core/trajectory_generators.h"
#include "sim/trace_csv.h"

namespace quadtune {
namespace {

struct Flight {
  VehicleParams model = crazyflie2();
  Gains gains = published_gains();
  QuinticTrajectory trajectory = default_trajectory();
  Scenario scenario;
  SimulationOptions options;
  CrazySExtras crazys;

  RolloutResult fly(TraceSink* trace = nullptr) const {
    return quadtune::fly({model, gains, trajectory, scenario, options, crazys}, trace);
  }
};

Flight on(PlantKind plant) {
  Flight f;
  f.scenario.plant = plant;
  return f;
}

TEST(Rollout, PublishedSetDivergesOnTheDesignModel) {
  // Reference sheet: kd = 1 leaves the x/y loop nearly undamped and the attitude lag tips it.
  const RolloutResult r = on(PlantKind::kDesign).fly();
  EXPECT_EQ(r.status, RolloutStatus::kDiverged);
  EXPECT_GT(r.failure_time_s, 5.0);
  EXPECT_LT(r.failure_time_s, 40.0);
}

TEST(Rollout, PublishedSetWithMoreDampingTracksTheDesignModelToAMillimetre) {
  Flight f = on(PlantKind::kDesign);
  f.gains.kd = 5.0;
  const RolloutResult r = f.fly();
  ASSERT_EQ(r.status, RolloutStatus::kOk) << describe(r, f.options.limits);
  EXPECT_LT(r.metrics.max_position_error_m, 1e-3);
  EXPECT_EQ(r.metrics.saturation_fraction, 0.0);
  EXPECT_NEAR(r.metrics.final_rotor_speed_rad_s, hover_rotor_speed(f.model), 0.01);
}

// Golden values of the published set on the CrazyS plant (default scenario: no mismatch, no
// disturbance, 1 kHz, 70 s). They pin the plant, the controller and the metrics together; the
// tolerance (0.5 % relative) admits last-bit changes in arithmetic order, not a change of model.
TEST(Rollout, PublishedSetFliesTheCrazySPlant) {
  const Flight f = on(PlantKind::kCrazyS);
  const RolloutResult r = f.fly();
  ASSERT_EQ(r.status, RolloutStatus::kOk) << describe(r, f.options.limits);
  const Metrics& m = r.metrics;
  EXPECT_DOUBLE_EQ(m.flown_time_s, 70.0);
  auto near = [](double actual, double golden, const char* name) {
    EXPECT_NEAR(actual, golden, 5e-3 * std::abs(golden)) << name;
  };
  near(m.rms_position_error_m, 0.078475, "rms_position_error_m");
  near(m.max_position_error_m, 0.152524, "max_position_error_m");
  near(m.rms_axis_error_m.x(), 0.058268, "rms_error_x_m");
  near(m.rms_axis_error_m.y(), 0.052390, "rms_error_y_m");
  near(m.rms_axis_error_m.z(), 0.0042940, "rms_error_z_m");
  near(m.rms_attitude_error_rad, 0.179013, "rms_attitude_error_rad");
  near(m.saturation_fraction, 0.169886, "saturation_fraction");
  near(m.final_rotor_speed_rad_s, 2271.584, "final_rotor_speed_rad_s");
  near(m.chattering_rad_s2, 31.3799, "chattering");
  near(m.control_effort_rad_s, 196.106, "control_effort_rad_s");
  EXPECT_NEAR(m.peak_rotor_speed_rad_s, 2618.0, 1e-9);  // The rotors meet their limit (seed VI.B).
}

// The commanded-tilt metrics agree with the trace's desired angles: the maximum exactly, the
// share over a limit exactly, the 99th percentile within the histogram's resolution.
TEST(Rollout, CommandedTiltMetricsMatchTheTrace) {
  struct Tilts : TraceSink {
    std::vector<double> deg;
    void record(const TraceRow& row) override {
      const double c = std::cos(row.desired_euler_rad[0]) * std::cos(row.desired_euler_rad[1]);
      deg.push_back(std::acos(std::min(c, 1.0)) * 180.0 / M_PI);
    }
  };
  Flight f = on(PlantKind::kCrazyS);
  f.options.max_commanded_tilt_rad = 30.0 * M_PI / 180.0;
  f.options.max_commanded_tilt_peak_rad = 35.0 * M_PI / 180.0;
  Tilts tilts;
  const RolloutResult r = f.fly(&tilts);
  ASSERT_EQ(r.status, RolloutStatus::kOk);
  std::vector<double> sorted = tilts.deg;
  std::sort(sorted.begin(), sorted.end());
  const double n = static_cast<double>(sorted.size());
  const double p99 = sorted[static_cast<std::size_t>(std::ceil(0.99 * n)) - 1];
  const Metrics& m = r.metrics;
  EXPECT_NEAR(m.commanded_tilt_max_deg, sorted.back(), 1e-6);
  // Within one bin of sin^2 (1 / 1024), in degrees at this angle.
  const double bin_deg = (1.0 / 1024) / std::sin(2 * p99 * M_PI / 180.0) * 180.0 / M_PI;
  EXPECT_NEAR(m.commanded_tilt_p99_deg, p99, bin_deg);
  const double over = std::count_if(sorted.begin(), sorted.end(), [](double d) { return d > 30.0; });
  EXPECT_DOUBLE_EQ(m.commanded_tilt_over_limit_fraction, over / n);
  const double over_peak =
      std::count_if(sorted.begin(), sorted.end(), [](double d) { return d > 35.0; });
  EXPECT_DOUBLE_EQ(m.commanded_tilt_over_peak_fraction, over_peak / n);
  EXPECT_GT(over_peak, 0.0);
  // The published set stays below the default limit of 40 deg on the default flight.
  EXPECT_NEAR(m.commanded_tilt_max_deg, 39.3, 0.1);
  EXPECT_GT(m.commanded_tilt_over_limit_fraction, 0.0);  // But not below 30.
}

// The waypoints of a steep descent make the z law ask for no thrust (u1 < 0) while the x error is
// a few micrometres: the outer loop now commands next to no tilt there, where dividing by a
// guard commanded +-90 deg and tipped the vehicle by 0.13 rad.
TEST(Rollout, NoThrustDoesNotTipTheVehicle) {
  Flight f = on(PlantKind::kCrazyS);
  f.trajectory = QuinticTrajectory({{0.0, {0, 0, 1}}, {0.5, {0.001, 0, 0.5}}});
  struct Worst : TraceSink {
    double tilt_command = 0.0, tilt = 0.0;
    int no_thrust_steps = 0;
    void record(const TraceRow& row) override {
      if (row.wrench[0] <= 0.0) ++no_thrust_steps;
      tilt_command = std::max({tilt_command, std::abs(row.desired_euler_rad[0]),
                               std::abs(row.desired_euler_rad[1])});
      tilt = std::max({tilt, std::abs(row.euler_rad[0]), std::abs(row.euler_rad[1])});
    }
  } worst;
  f.fly(&worst);
  EXPECT_GT(worst.no_thrust_steps, 100);
  // Before: +-1.5708 rad commanded, 0.13 rad flown; what is left is the millimetre of x travel.
  EXPECT_LT(worst.tilt_command, 0.05);
  EXPECT_LT(worst.tilt, 0.03);
}

// With drag, rolling moment and motor lag off and Gazebo's gravity replaced by the model's, the
// full rigid body must agree with eqs (1)-(6) on a gentle flight: the remaining differences are the
// design model's use of Euler rates in place of body rates, second order in the small angles.
TEST(Rollout, CrazySPlantWithoutItsExtrasAgreesWithTheDesignModel) {
  Flight f;
  f.gains.kd = 5.0;
  f.trajectory = QuinticTrajectory({{0.0, {0, 0, 1}}, {8.0, {0.5, 0.3, 1.2}}, {16, {0, 0.5, 1}}});
  f.options.hold_s = 2.0;
  f.crazys.rotor_drag_coefficient = 0.0;
  f.crazys.rolling_moment_coefficient = 0.0;
  f.crazys.motor_time_constant_up_s = 1e-12;
  f.crazys.motor_time_constant_down_s = 1e-12;
  f.crazys.gravity_m_s2 = f.model.gravity_m_s2;
  std::ostringstream design_csv, crazys_csv;
  CsvTraceWriter design_trace(design_csv, {}), crazys_trace(crazys_csv, {});
  f.scenario.plant = PlantKind::kDesign;
  const RolloutResult design = f.fly(&design_trace);
  f.scenario.plant = PlantKind::kCrazyS;
  const RolloutResult crazys = f.fly(&crazys_trace);
  ASSERT_EQ(design.status, RolloutStatus::kOk);
  ASSERT_EQ(crazys.status, RolloutStatus::kOk);
  // Row by row: x, y, z (columns 1..3) within 1 micrometre, roll and pitch (4, 5) within 1e-5 rad
  // (measured: 3.2e-8 m and 1.8e-7 rad).
  std::istringstream a(design_csv.str()), b(crazys_csv.str());
  std::string row_a, row_b;
  std::getline(a, row_a);
  std::getline(b, row_b);
  int rows = 0;
  double worst_position = 0.0, worst_angle = 0.0;
  while (std::getline(a, row_a) && std::getline(b, row_b)) {
    std::istringstream fa(row_a), fb(row_b);
    std::string va, vb;
    for (int col = 0; col <= 5; ++col) {
      std::getline(fa, va, ',');
      std::getline(fb, vb, ',');
      const double d = std::abs(std::stod(va) - std::stod(vb));
      if (col >= 1 && col <= 3) worst_position = std::max(worst_position, d);
      if (col >= 4) worst_angle = std::max(worst_angle, d);
    }
    ++rows;
  }
  RecordProperty("worst_position_difference_m", fmt::format("{:.3g}", worst_position));
  RecordProperty("worst_angle_difference_rad", fmt::format("{:.3g}", worst_angle));
  EXPECT_EQ(rows, 18000);
  EXPECT_LT(worst_position, 1e-6);
  EXPECT_LT(worst_angle, 1e-5);
  EXPECT_NEAR(design.metrics.rms_position_error_m, crazys.metrics.rms_position_error_m, 1e-6);
}

// Facing along a circle (the yaw reference turns a full turn) the design model tracks as well
// as it does facing one way (within 10 %: the attitude loops differ, the outer loop's force
// does not): the outer loop tilts in the heading frame, and the yaw law's desired acceleration
// keeps s4 near zero (the zero-order hold's lag is all that is left). The trace shows psi_d.
TEST(Rollout, TheDesignModelFliesACircleFacingAlongIt) {
  Flight f = on(PlantKind::kDesign);
  f.gains.kd = 5.0;
  f.options.hold_s = 1.0;
  CircleShape circle;
  circle.tangent_heading = true;
  f.trajectory = circle_trajectory(circle);
  std::ostringstream trace;
  CsvTraceWriter writer(trace, {});
  const RolloutResult turning = f.fly(&writer);
  ASSERT_EQ(turning.status, RolloutStatus::kOk) << describe(turning, f.options.limits);
  circle.tangent_heading = false;
  f.trajectory = circle_trajectory(circle);
  const RolloutResult fixed = f.fly();
  ASSERT_EQ(fixed.status, RolloutStatus::kOk) << describe(fixed, f.options.limits);
  EXPECT_LT(turning.metrics.rms_yaw_error_rad, 1e-4);
  EXPECT_LT(turning.metrics.rms_position_error_m, 1.1 * fixed.metrics.rms_position_error_m);
  EXPECT_LT(turning.metrics.max_position_error_m, 1.1 * fixed.metrics.max_position_error_m);
  // The trace's desired yaw at the end of the first lap: a full turn past pi/2, not wrapped.
  std::string line, last;
  std::istringstream rows(trace.str());
  std::getline(rows, line);
  std::vector<std::string> header;
  for (std::stringstream h(line); std::getline(h, last, ',');) header.push_back(last);
  const auto column = std::find(header.begin(), header.end(), "yaw_des_rad") - header.begin();
  ASSERT_LT(column, static_cast<long>(header.size())) << line;
  while (std::getline(rows, line)) last = line;
  std::vector<std::string> fields;
  for (std::stringstream r(last); std::getline(r, line, ',');) fields.push_back(line);
  EXPECT_NEAR(std::stod(fields[column]), 2 * M_PI + M_PI / 2, 1e-12);
}

TEST(Rollout, TwoRunsGiveByteIdenticalTraces) {
  Flight f = on(PlantKind::kCrazyS);
  f.scenario.seed = 42;
  f.scenario.disturbances.noise = {0.002, 0.01, 0.002, 0.02};
  f.scenario.disturbances.wind.gust_intensity_m_s = 0.02;
  f.options.hold_s = 0.0;
  std::ostringstream first, second;
  CsvTraceWriter a(first, {"same header"}), b(second, {"same header"});
  const RolloutResult r = f.fly(&a);
  ASSERT_EQ(r.status, RolloutStatus::kOk) << describe(r, f.options.limits);
  f.fly(&b);
  EXPECT_GT(first.str().size(), 30000000u);
  EXPECT_TRUE(first.str() == second.str());
}

TEST(Rollout, SeedChangesOnlySeededFlights) {
  Flight f = on(PlantKind::kCrazyS);
  f.options.hold_s = 0.0;
  f.scenario.seed = 1;
  const double calm_1 = f.fly().metrics.rms_position_error_m;
  f.scenario.seed = 2;
  EXPECT_EQ(f.fly().metrics.rms_position_error_m, calm_1);  // Nothing random is switched on.
  f.scenario.disturbances.noise.position_m = 0.005;
  const double noisy_2 = f.fly().metrics.rms_position_error_m;
  f.scenario.seed = 1;
  const double noisy_1 = f.fly().metrics.rms_position_error_m;
  EXPECT_NE(noisy_1, noisy_2);
  EXPECT_NE(noisy_1, calm_1);
}

TEST(Rollout, WindPushesOnlyTheCrazySPlant) {
  for (const PlantKind plant : {PlantKind::kDesign, PlantKind::kCrazyS}) {
    Flight f = on(plant);
    f.gains.kd = 5.0;
    const double calm = f.fly().metrics.rms_position_error_m;
    f.scenario.disturbances.wind.mean_m_s = {1.0, 0.0, 0.0};
    const double windy = f.fly().metrics.rms_position_error_m;
    if (plant == PlantKind::kDesign) {
      EXPECT_EQ(windy, calm);  // No aerodynamics in eqs (1)-(6).
    } else {
      EXPECT_GT(windy, calm * 1.05);
    }
  }
}

TEST(Rollout, ControlDelayDegradesTracking) {
  Flight f = on(PlantKind::kDesign);
  f.gains.kd = 5.0;
  const double prompt = f.fly().metrics.rms_position_error_m;
  f.scenario.disturbances.control_delay_steps = 20;
  const RolloutResult late = f.fly();
  EXPECT_GT(late.metrics.rms_position_error_m, 10 * prompt);
}

TEST(Rollout, MassMismatchShowsInHoverSpeed) {
  Flight f = on(PlantKind::kCrazyS);
  f.scenario.mismatch.mass_scale = 1.1;
  const RolloutResult r = f.fly();
  ASSERT_EQ(r.status, RolloutStatus::kOk);
  // Hover needs sqrt(1.1 m g / (4 kF)) on the real plant whatever the controller believes.
  EXPECT_NEAR(r.metrics.final_rotor_speed_rad_s, std::sqrt(1.1 * 0.027 * 9.8 / (4 * 1.28192e-8)),
              2.0);
}

TEST(Rollout, ControlRatesShareOneClock) {
  for (const double rate : {500.0, 250.0, 100.0}) {
    Flight f = on(PlantKind::kDesign);
    f.gains.kd = 5.0;
    f.options.control_rate_hz = rate;
    const RolloutResult r = f.fly();
    EXPECT_DOUBLE_EQ(r.metrics.flown_time_s, 70.0) << rate;
  }
}

TEST(Rollout, ReportsGroundImpact) {
  Flight f = on(PlantKind::kCrazyS);
  f.trajectory = QuinticTrajectory({{0.0, {0, 0, 2}}, {1.0, {0, 0, 2}}});
  f.gains.k[0] = 0.0;  // No z feedback at all...
  f.gains.lambda[0] = 0.0;
  f.scenario.mismatch.thrust_coefficient_scale = 0.3;  // ...and a third of the thrust.
  f.options.hold_s = 5.0;
  f.options.limits.max_position_error_m = 10.0;
  const RolloutResult r = f.fly();
  EXPECT_EQ(r.status, RolloutStatus::kDiverged);
  EXPECT_EQ(r.reason, FailureReason::kGroundImpact);
  EXPECT_GT(r.failure_value, 1.0);
  EXPECT_LT(r.metrics.flown_time_s, r.flight_duration_s);
}

// A gentle touchdown where the reference flies is a failure (landed), with the reference's
// height as its value; the same touchdown on a reference at ground level is not.
TEST(Rollout, ReportsLandingWhereTheReferenceFlies) {
  Flight f = on(PlantKind::kCrazyS);
  f.trajectory = QuinticTrajectory({{0.0, {0, 0, 0.3}}, {1.0, {0, 0, 0.3}}});
  f.gains.k[0] = 0.0;  // No z feedback...
  f.gains.lambda[0] = 0.0;
  f.scenario.mismatch.mass_scale = 1.1;  // ...and a tenth too heavy: it sinks slowly.
  f.options.hold_s = 5.0;
  const RolloutResult r = f.fly();
  EXPECT_EQ(r.status, RolloutStatus::kDiverged);
  EXPECT_EQ(r.reason, FailureReason::kLanded) << to_string(r.reason);
  EXPECT_DOUBLE_EQ(r.failure_value, 0.3);
  EXPECT_GT(r.failure_time_s, 0.5);               // sqrt(2 * 0.3 m / (0.09 g)) = 0.83 s to fall.
  f.options.limits.max_touchdown_height_m = 0.5;  // The reference counts as on the ground.
  EXPECT_EQ(f.fly().status, RolloutStatus::kOk);
}

// A vehicle too weak to lift off sits where it started with a bounded error (about 1 m under a
// 1 m reference): once it has sat for over a second with the reference in the air, it failed.
TEST(Rollout, ReportsAVehicleThatNeverTakesOff) {
  Flight f = on(PlantKind::kCrazyS);
  f.trajectory = QuinticTrajectory({{0.0, {0, 0, 0}}, {2.0, {0, 0, 1}}, {6.0, {0, 0, 1}}});
  f.scenario.mismatch.mass_scale = 1.4;  // Above full thrust: thrust-to-weight is 1.33.
  f.options.hold_s = 0.0;
  f.options.limits.max_all_rotors_at_limit_s = 100.0;  // Not a runaway: a grounded vehicle.
  const RolloutResult r = f.fly();
  EXPECT_EQ(r.status, RolloutStatus::kDiverged);
  EXPECT_EQ(r.reason, FailureReason::kLanded) << to_string(r.reason);
  EXPECT_GT(r.failure_value, 0.1);  // The reference height when it failed.
  EXPECT_LT(r.failure_time_s, 3.0);
}

TEST(Rollout, ValidatesOptions) {
  SimulationOptions o;
  EXPECT_NO_THROW(validate(o));
  o.plant_step_s = 2e-3;  // Longer than the 1 ms control period.
  EXPECT_THROW(validate(o), std::invalid_argument);
  o = {};
  o.plant_step_s = 0.3e-3;  // 1 ms is not a whole number of 0.3 ms steps.
  EXPECT_THROW(validate(o), std::invalid_argument);
  o = {};
  o.control_rate_hz = 0.0;
  EXPECT_THROW(validate(o), std::invalid_argument);
  o = {};
  o.hold_s = NAN;
  EXPECT_THROW(validate(o), std::invalid_argument);
}

}  // namespace
}  // namespace quadtune
