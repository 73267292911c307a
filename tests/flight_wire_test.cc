// A batch of flights sent as bytes to another rank flies there to the same bits as here, and a
// message cut short is refused rather than flown.
#include "cluster/flight_wire.h"

#include <cstring>
#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>

#include "tuner/flight_runner.h"

namespace quadtune {
namespace {

TEST(FlightWire, DecodedFlightsFlyToTheSameBitsAsTheOriginals) {
  const VehicleParams model = crazyflie2();
  const QuinticTrajectory short_flight({{0, {0, 0, 0}}, {2, {0.3, 0, 0.5}}});
  const QuinticTrajectory other_flight({{0, {0, 0, 0}}, {1.5, {0, -0.4, 0.8}}});
  std::vector<Gains> gains(6, published_gains());
  std::vector<Scenario> scenarios(6);
  std::vector<SimulationOptions> options(6);
  for (int i = 0; i < 6; ++i) {
    gains[i].kd = 1.0 + 0.7 * i;
    scenarios[i].seed = 40 + i;
    scenarios[i].plant = i % 2 ? PlantKind::kDesign : PlantKind::kCrazyS;
    options[i].hold_s = 0.5 + 0.1 * i;
  }
  scenarios[2].mismatch = {1.1, 0.9, 1.05, 0.95, 1.3};
  scenarios[3].disturbances.wind.gust_intensity_m_s = 0.02;
  scenarios[4].disturbances.noise = {0.001, 0.005, 0.002, 0.01};
  scenarios[5].mismatch.thrust_coefficient_scale = 0.6;  // Cannot hold itself up: fails early.
  std::vector<RolloutInputs> inputs;
  for (int i = 0; i < 6; ++i) {
    inputs.push_back(
        {model, gains[i], i < 3 ? short_flight : other_flight, scenarios[i], options[i]});
  }
  std::vector<const RolloutInputs*> pointers;
  for (const RolloutInputs& in : inputs) pointers.push_back(&in);

  std::vector<RolloutResult> here(6), there(6);
  fly_here(pointers.data(), pointers.size(), here.data(), 1);
  const std::vector<char> bytes = encode_flights(pointers.data(), pointers.size());
  const DecodedFlights decoded(bytes);
  ASSERT_EQ(decoded.size(), 6u);
  std::vector<RolloutResult> flown(6);
  fly_here(decoded.inputs(), decoded.size(), flown.data(), 2);
  decode_results(encode_results(flown), there.data(), there.size());
  for (int i = 0; i < 6; ++i) {
    // Byte for byte: every field of the result, padding aside, as the files would print it.
    EXPECT_EQ(here[i].status, there[i].status) << i;
    EXPECT_EQ(here[i].failure_time_s, there[i].failure_time_s) << i;
    EXPECT_EQ(here[i].metrics.rms_position_error_m, there[i].metrics.rms_position_error_m) << i;
    EXPECT_EQ(here[i].metrics.chattering_rad_s2, there[i].metrics.chattering_rad_s2) << i;
    EXPECT_EQ(here[i].metrics.saturation_fraction, there[i].metrics.saturation_fraction) << i;
    EXPECT_EQ(here[i].metrics.flown_time_s, there[i].metrics.flown_time_s) << i;
    EXPECT_EQ(here[i].metrics.rms_axis_error_m, there[i].metrics.rms_axis_error_m) << i;
  }
  EXPECT_NE(here[5].status, RolloutStatus::kOk);
  EXPECT_NE(here[0].metrics.rms_position_error_m, here[3].metrics.rms_position_error_m);
}

TEST(FlightWire, AMessageCutShortIsRefused) {
  const VehicleParams model = crazyflie2();
  const QuinticTrajectory trajectory({{0, {0, 0, 0}}, {1, {0, 0, 0.3}}});
  const Gains gains = published_gains();
  const Scenario scenario;
  const SimulationOptions options;
  const RolloutInputs in{model, gains, trajectory, scenario, options};
  const RolloutInputs* pointer = &in;
  std::vector<char> bytes = encode_flights(&pointer, 1);
  bytes.pop_back();
  EXPECT_THROW(DecodedFlights{bytes}, std::runtime_error);
  bytes.push_back(0);
  bytes.push_back(0);
  EXPECT_THROW(DecodedFlights{bytes}, std::runtime_error);
  RolloutResult result;
  EXPECT_THROW(decode_results(std::vector<char>(3), &result, 1), std::runtime_error);
}

}  // namespace
}  // namespace quadtune
