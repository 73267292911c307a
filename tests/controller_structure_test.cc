// The flight stack's structure around the seed's laws (core/controller_structure.h), each part
// against its definition: the tilt limit and thrust priority on the outer loop's command, the
// measured heading, and the seed's structure as the controller it always was.
#include "core/controller_structure.h"

#include <cmath>
#include <stdexcept>

#include <gtest/gtest.h>

#include "core/desaturation.h"
#include "core/lanes.h"
#include "core/smc_controller.h"
#include "sim/rollout.h"

namespace quadtune {
namespace {

constexpr double kRadPerDeg = M_PI / 180.0;

ReferencePoint hover_at(const Eigen::Vector3d& p) {
  return {p, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
}

Measurement<double> at_rest(const Eigen::Vector3d& p) {
  return {p, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
}

double commanded_tilt_rad(const ControlOutput<double>& out) {
  return std::asin(std::sqrt(out.commanded_tilt_sin2));
}

Gains with(ControllerStructure structure) {
  Gains g = published_gains();
  g.structure = structure;
  return g;
}

TEST(ControllerStructure, TheDefaultIsTheSeedsAndDescribesItself) {
  EXPECT_EQ(Gains{}.structure, seed_structure());
  EXPECT_FALSE(seed_structure().limits_tilt());
  EXPECT_EQ(describe(seed_structure()), "seed");
  EXPECT_EQ(describe(flight_stack_structure(40)),
            "tilt-limit 40 deg, thrust priority, desaturate, measured heading");
}

TEST(ControllerStructure, BadFieldsAreNamed) {
  ControllerStructure s;
  s.max_tilt_deg = 0.0;
  EXPECT_THROW(validate(s), std::invalid_argument);
  s = {};
  s.max_thrust_fraction = 1.5;
  try {
    validate(s);
    ADD_FAILURE();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("thrust-budget"), std::string::npos) << e.what();
  }
  s = {};
  s.yaw_margin = -0.1;
  EXPECT_THROW(validate(s), std::invalid_argument);
  EXPECT_THROW(parse_allocation_mode("clip"), std::invalid_argument);
  EXPECT_EQ(parse_allocation_mode("desaturate"), AllocationMode::kDesaturate);
}

// Drag feedforward against its definition: on the reference, moving at v with no error, the
// outer loop asks for the acceleration D v, so the pitch is asin(m D v_x / u1) and the roll
// -asin(m D v_y / u1); without it (the seed's structure) it asks for nothing.
TEST(ControllerStructure, DragFeedforwardAsksForTheDragOfTheReferenceVelocity) {
  const VehicleParams model = crazyflie2();
  ControllerStructure s;
  s.drag_feedforward_per_s = 27.0;
  SmcController<double> forward(model, with(s));
  SmcController<double> seed(model, published_gains());
  const Eigen::Vector3d velocity(0.12, -0.05, 0.0);
  const ReferencePoint ref{{0, 0, 1}, velocity, Eigen::Vector3d::Zero()};
  const Measurement<double> on_it{
      {0, 0, 1}, velocity, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
  const ControlOutput<double> out = forward.update(on_it, ref);
  const double u1 = out.wrench[0];
  EXPECT_NEAR(u1, model.mass_kg * model.gravity_m_s2, 1e-12);  // Level, on its altitude.
  EXPECT_NEAR(out.pitch_desired_rad, std::asin(model.mass_kg * 27.0 * 0.12 / u1), 1e-12);
  EXPECT_NEAR(out.roll_desired_rad, -std::asin(model.mass_kg * 27.0 * -0.05 / u1), 1e-12);
  const ControlOutput<double> none = seed.update(on_it, ref);
  EXPECT_EQ(none.pitch_desired_rad, 0.0);
  EXPECT_EQ(none.roll_desired_rad, 0.0);
  EXPECT_NE(describe(s).find("drag feedforward 27 /s"), std::string::npos) << describe(s);
  s.drag_feedforward_per_s = -1.0;
  EXPECT_THROW(validate(s), std::invalid_argument);
}

// On the CrazyS plant, whose rotors drag, the feedforward of the plant's own drag (4 c_d w_hover
// / m) takes most of the tracking error a steady speed costs: a slow sideways move (0.3 m in
// 8 s, within the published set's authority) flown with it lags its reference by less than half
// as much as without.
TEST(ControllerStructure, DragFeedforwardOfThePlantsDragCutsTheLagOfASteadyMove) {
  const VehicleParams model = crazyflie2();
  const CrazySExtras plant;
  const double hover =
      std::sqrt(model.mass_kg * model.gravity_m_s2 / (4.0 * model.thrust_coefficient));
  const double drag = 4.0 * plant.rotor_drag_coefficient * hover / model.mass_kg;
  EXPECT_NEAR(drag, 27.15, 0.01);  // 4 x 8.06428e-5 /rad x 2273 rad/s / 0.027 kg.
  const QuinticTrajectory move(
      std::vector<Waypoint>{{0.0, {0, 0, 0}}, {3.0, {0, 0, 1}}, {11.0, {0.3, 0, 1}}});
  Scenario scenario;
  scenario.plant = PlantKind::kCrazyS;
  SimulationOptions options;
  options.hold_s = 1.0;
  ControllerStructure s;
  s.drag_feedforward_per_s = drag;
  const RolloutResult with_ff = fly({model, with(s), move, scenario, options, plant, std::nullopt});
  const RolloutResult without =
      fly({model, published_gains(), move, scenario, options, plant, std::nullopt});
  ASSERT_EQ(with_ff.status, RolloutStatus::kOk);
  ASSERT_EQ(without.status, RolloutStatus::kOk);
  EXPECT_LT(with_ff.metrics.rms_axis_error_m.x(), 0.5 * without.metrics.rms_axis_error_m.x())
      << with_ff.metrics.rms_axis_error_m.x() << " against "
      << without.metrics.rms_axis_error_m.x();
}

// A command far beyond the limit along x is scaled back onto it exactly: one axis, so the
// commanded tilt is the pitch, asin(F / u1) of the scaled force.
TEST(ControllerStructure, TheTiltLimitCapsTheCommandAlongOneAxis) {
  const VehicleParams model = crazyflie2();
  ControllerStructure s;
  s.max_tilt_deg = 20;
  SmcController<double> limited(model, with(s));
  SmcController<double> seed(model, published_gains());
  const Measurement<double> behind = at_rest({-0.5, 0, 1});
  const ControlOutput<double> out = limited.update(behind, hover_at({0, 0, 1}));
  EXPECT_GT(commanded_tilt_rad(seed.update(behind, hover_at({0, 0, 1}))), 60 * kRadPerDeg);
  EXPECT_NEAR(out.pitch_desired_rad, 20 * kRadPerDeg, 1e-12);
  EXPECT_NEAR(out.roll_desired_rad, 0.0, 1e-15);
  // Within the limit the command is the seed's, bit for bit.
  const Measurement<double> near = at_rest({-0.001, 0.001, 1});
  SmcController<double> limited_again(model, with(s));
  SmcController<double> seed_again(model, published_gains());
  const ControlOutput<double> a = limited_again.update(near, hover_at({0, 0, 1}));
  const ControlOutput<double> b = seed_again.update(near, hover_at({0, 0, 1}));
  EXPECT_EQ(a.pitch_desired_rad, b.pitch_desired_rad);
  EXPECT_EQ(a.roll_desired_rad, b.roll_desired_rad);
  EXPECT_EQ(a.rotor_speed_command, b.rotor_speed_command);
}

// On a diagonal the force is scaled as a vector: its direction (the ratio of the two sines)
// is kept, and the commanded tilt is within the limit.
TEST(ControllerStructure, TheTiltLimitKeepsTheDirection) {
  const VehicleParams model = crazyflie2();
  ControllerStructure s;
  s.max_tilt_deg = 25;
  SmcController<double> limited(model, with(s));
  const ControlOutput<double> out = limited.update(at_rest({-0.6, 0.3, 1}), hover_at({0, 0, 1}));
  // Behind in x by twice what it is ahead in y: sin(pitch_d) = -2 sin(roll_d), as unlimited.
  EXPECT_NEAR(std::sin(out.pitch_desired_rad), -2.0 * -std::sin(out.roll_desired_rad), 1e-12);
  EXPECT_LE(commanded_tilt_rad(out), 25 * kRadPerDeg + 1e-12);
  EXPECT_GT(commanded_tilt_rad(out), 20 * kRadPerDeg);
}

// Thrust priority: where the z law asks for a vertical thrust T_z, the tilt is at most
// acos(T_z / T_avail), the tilt at which the thrust available still holds T_z up.
TEST(ControllerStructure, ThrustPriorityLeavesTheVerticalThrustItsShare) {
  const VehicleParams model = crazyflie2();
  ControllerStructure s;
  s.thrust_priority = true;
  s.max_thrust_fraction = 0.9;
  SmcController<double> controller(model, with(s));
  // At the reference height and at rest the z law asks for the weight: T_z = m g.
  const ControlOutput<double> out = controller.update(at_rest({-1.0, 0, 1}), hover_at({0, 0, 1}));
  const double full = 4 * model.thrust_coefficient * std::pow(model.max_rotor_speed_rad_s, 2);
  const double allowed = std::acos(model.mass_kg * model.gravity_m_s2 / (0.9 * full));
  EXPECT_NEAR(commanded_tilt_rad(out), allowed, 1e-9);
  // Lower, the z law asks for more and the tilt allowed shrinks; far below, none is left.
  SmcController<double> low(model, with(s));
  EXPECT_LT(commanded_tilt_rad(low.update(at_rest({-1.0, 0, 0.95}), hover_at({0, 0, 1}))), allowed);
  SmcController<double> sinking(model, with(s));
  EXPECT_EQ(sinking.update(at_rest({-1.0, 0, 0.0}), hover_at({0, 0, 1})).commanded_tilt_sin2, 0.0);
}

// A horizontal margin keeps a share of the thrust for the horizontal command however much the
// vertical asks for (PX4's MPC_THR_XY_MARG): far below the reference the z law asks for more
// than full thrust, which leaves no tilt without the margin and asin(margin) with it.
TEST(ControllerStructure, AHorizontalMarginKeepsTiltWhenThrustIsShort) {
  const VehicleParams model = crazyflie2();
  ControllerStructure s;
  s.thrust_priority = true;
  SmcController<double> altitude_first(model, with(s));
  const Measurement<double> low_and_behind = at_rest({-1.0, 0, 0.0});
  EXPECT_EQ(altitude_first.update(low_and_behind, hover_at({0, 0, 1})).commanded_tilt_sin2, 0.0);
  s.horizontal_margin = 0.3;
  SmcController<double> keeps(model, with(s));
  const ControlOutput<double> out = keeps.update(low_and_behind, hover_at({0, 0, 1}));
  EXPECT_NEAR(std::sin(out.pitch_desired_rad), 0.3, 1e-12);
  // A small horizontal force is kept whole: the margin never asks for more than the force.
  SmcController<double> small(model, with(s));
  const ControlOutput<double> near = small.update(at_rest({-0.001, 0, 0.0}), hover_at({0, 0, 1}));
  SmcController<double> unlimited(model, published_gains());
  EXPECT_NEAR(near.pitch_desired_rad,
              unlimited.update(at_rest({-0.001, 0, 0.0}), hover_at({0, 0, 1})).pitch_desired_rad,
              1e-15);
}

// Heading protection: the yaw pass gets |yaw error| / ramp of the margin. At no yaw error the
// allocation is the margin-free one, bit for bit; beyond the ramp it has the whole margin.
TEST(ControllerStructure, TheYawMarginGrowsWithTheHeadingError) {
  const VehicleParams model = crazyflie2();
  const Allocation allocation(model);
  const double top = model.max_rotor_speed_rad_s * model.max_rotor_speed_rad_s;
  const Desaturation none(allocation, 0.0, top, 0.0), whole(allocation, 0.0, top, 0.15);
  const Eigen::Vector4d u(model.mass_kg * model.gravity_m_s2, 1e-4, 2e-4, -5e-3);
  EXPECT_EQ(whole.squared_speeds(u, 0.0), none.squared_speeds(u));
  EXPECT_LT((whole.squared_speeds(u, 1.0) - whole.squared_speeds(u)).norm(), 1e-9 * top);
  // Half the share: a yaw torque between none's and the whole margin's (both negative).
  const Mixer mixer(model);
  const double half = mixer.wrench(Eigen::Vector4d(whole.squared_speeds(u, 0.5)))[3];
  EXPECT_LT(half, mixer.wrench(Eigen::Vector4d(none.squared_speeds(u)))[3]);
  EXPECT_GT(half, mixer.wrench(Eigen::Vector4d(whole.squared_speeds(u)))[3]);
  // In the controller: a yaw error far beyond the ramp earns the whole margin, none earns none.
  ControllerStructure ramped = flight_stack_structure(90);
  ramped.yaw_margin = 0.15;
  ramped.yaw_margin_ramp_deg = 45;
  ControllerStructure fixed = ramped;
  fixed.yaw_margin_ramp_deg = 0;
  ControllerStructure free = ramped;
  free.yaw_margin = 0;
  auto commands = [&](const ControllerStructure& st, double yaw) {
    SmcController<double> c(model, with(st));
    Measurement<double> y = at_rest({0, 0, 0.9});  // Low: the z law asks for much thrust.
    y.euler_rad.z() = yaw;
    y.euler_rate_rad_s.z() = 20.0;  // And the yaw law for much torque.
    return c.update(y, hover_at({0, 0, 1})).rotor_speed_command;
  };
  EXPECT_EQ(commands(ramped, 0.0), commands(free, 0.0));
  EXPECT_LT((commands(ramped, 2.0) - commands(fixed, 2.0)).norm(), 1e-6);
  EXPECT_NE(commands(ramped, 2.0), commands(free, 2.0));
}

// The measured heading: with the vehicle turned 90 deg (nose along world +y), a reference
// ahead along world +x lies to its right, so the outer loop rolls right (phi_d > 0) and does not
// pitch; the seed's frame would pitch as if the nose were still along x.
TEST(ControllerStructure, TheMeasuredHeadingTurnsTheForceIntoTheBodysFrame) {
  const VehicleParams model = crazyflie2();
  ControllerStructure s;
  s.measured_heading = true;
  Measurement<double> turned = at_rest({-0.01, 0, 1});
  turned.euler_rad.z() = M_PI / 2;
  SmcController<double> measured(model, with(s));
  const ControlOutput<double> out = measured.update(turned, hover_at({0, 0, 1}));
  EXPECT_GT(out.roll_desired_rad, 0.0);
  EXPECT_NEAR(out.pitch_desired_rad, 0.0, 1e-12);
  SmcController<double> seed(model, published_gains());
  const ControlOutput<double> as_seed = seed.update(turned, hover_at({0, 0, 1}));
  EXPECT_NEAR(out.roll_desired_rad, as_seed.pitch_desired_rad, 1e-12);
  // At zero yaw the measured heading is the seed's frame.
  SmcController<double> straight(model, with(s));
  SmcController<double> seed_straight(model, published_gains());
  const Measurement<double> behind = at_rest({-0.01, 0.02, 1});
  EXPECT_EQ(straight.update(behind, hover_at({0, 0, 1})).pitch_desired_rad,
            seed_straight.update(behind, hover_at({0, 0, 1})).pitch_desired_rad);
}

// Lanes of one batch share a structure: the controller refuses a mix, and fly_batch flies
// neighbours of different structures in batches of their own (each as it flies alone).
TEST(ControllerStructure, LanesShareOneStructure) {
  const VehicleParams model = crazyflie2();
  const Gains seed = published_gains();
  const Gains stack = with(flight_stack_structure(40));
  const Gains* mixed[4] = {&seed, &stack, &seed, &seed};
  EXPECT_THROW((SmcController<Lanes<4>>(model, mixed, 1e-3)), std::logic_error);

  const QuinticTrajectory trajectory = default_trajectory();
  const Scenario scenario;
  SimulationOptions options;
  options.hold_s = 0.0;
  const QuinticTrajectory short_flight({{0.0, {0, 0, 0}}, {3.0, {0.5, 0, 1}}});
  std::vector<RolloutInputs> inputs;
  for (int i = 0; i < 6; ++i) {
    inputs.push_back({model, i % 2 == 0 ? seed : stack, short_flight, scenario, options});
  }
  std::vector<const RolloutInputs*> pointers;
  for (const RolloutInputs& in : inputs) pointers.push_back(&in);
  std::vector<RolloutResult> batch(inputs.size());
  fly_batch(pointers.data(), pointers.size(), batch.data());
  for (std::size_t i = 0; i < inputs.size(); ++i) {
    const RolloutResult alone = fly(inputs[i]);
    EXPECT_EQ(batch[i].metrics.rms_position_error_m, alone.metrics.rms_position_error_m) << i;
  }
  EXPECT_NE(batch[0].metrics.rms_position_error_m, batch[1].metrics.rms_position_error_m);
}

// The flight stack flies the seed's published gains where the seed's structure cannot: a
// reference far faster than the vehicle (1 m sideways in 1 s on a plant with 15 % more mass).
TEST(ControllerStructure, TheFlightStackSurvivesAnInfeasibleReference) {
  const VehicleParams model = crazyflie2();
  const QuinticTrajectory fast({{0.0, {0, 0, 0}}, {5.0, {0, 0, 1}}, {6.0, {1, 0, 1}}});
  Scenario heavy;
  heavy.mismatch.mass_scale = 1.2;
  SimulationOptions options;
  const RolloutResult seed = fly({model, published_gains(), fast, heavy, options});
  const RolloutResult stack = fly({model, with(flight_stack_structure(90)), fast, heavy, options});
  EXPECT_NE(seed.status, RolloutStatus::kOk);
  EXPECT_EQ(stack.status, RolloutStatus::kOk) << describe(stack, options.limits);
}

}  // namespace
}  // namespace quadtune
