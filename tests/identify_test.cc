// Identification: known parameters of a perturbed plant come back from its simulated flight,
// within 1 % without noise and within the reported standard deviations with sensor noise; the
// flight's blind directions are named; bad records are clear errors.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "core/atomic_file.h"
#include "sim/rollout.h"
#include "sim/trace_csv.h"
#include "tuner/identify/identification.h"

namespace quadtune {
namespace {

using namespace identify;

// Every third window: the tests stay fast.
constexpr int kCoverageStride = 63;

// The nominal CrazyS plant, and the "true" one: 10-30 % off.
PlantParams nominal() { return PlantParams{crazyflie2(), CrazySExtras{}}; }
PlantParams perturbed() {
  PlantParams p = nominal();
  p.vehicle.mass_kg *= 1.15;
  p.vehicle.inertia_xx_kg_m2 *= 0.8;
  p.vehicle.inertia_yy_kg_m2 *= 0.85;
  p.vehicle.inertia_zz_kg_m2 *= 1.2;
  p.crazys.motor_time_constant_up_s *= 1.3;
  p.crazys.motor_time_constant_down_s *= 0.8;
  p.crazys.rotor_drag_coefficient *= 1.25;
  return p;
}

// An 8.5 s flight of the published set on `plant`, through quadtune's trace file. Written
// atomically: each test runs in a process of its own (gtest_discover_tests), each writes the same
// file at its start, and `ctest -j` runs them side by side, so a file truncated and written in
// place could be read half written by another test (a torn row: "29 fields, the header has 39").
std::string trace_file(const PlantParams& plant, const std::string& name,
                       const Gains& gains = published_gains()) {
  const VehicleParams model = crazyflie2();
  const QuinticTrajectory trajectory(std::vector<Waypoint>{
      {0.0, {0, 0, 0}}, {2.0, {0, 0, 1}}, {5.0, {1, 0, 1}}, {8.0, {1, 1, 1.3}}});
  Scenario scenario;
  SimulationOptions options;
  options.hold_s = 0.5;
  const RolloutInputs in{model, gains, trajectory, scenario, options, plant.crazys, plant.vehicle};
  const std::string path = (std::filesystem::temp_directory_path() / name).string();
  AtomicFile out(path);
  CsvTraceWriter writer(out.stream(), {"identify test"});
  const RolloutResult r = fly(in, &writer);
  EXPECT_EQ(r.status, RolloutStatus::kOk);
  out.commit();
  return path;
}

const std::string& perturbed_trace() {
  static const std::string path = trace_file(perturbed(), "identify_perturbed.csv");
  return path;
}

IdentifyOptions fit(const std::string& names) {
  IdentifyOptions o;
  o.fit = parse_fit_list(names);
  return o;
}

double true_value(PlantParameter k) {
  PlantParams p = perturbed();
  switch (k) {
    case kMass:
      return p.vehicle.mass_kg;
    case kInertiaXx:
      return p.vehicle.inertia_xx_kg_m2;
    case kInertiaYy:
      return p.vehicle.inertia_yy_kg_m2;
    case kInertiaZz:
      return p.vehicle.inertia_zz_kg_m2;
    case kMotorTimeConstantUp:
      return p.crazys.motor_time_constant_up_s;
    case kMotorTimeConstantDown:
      return p.crazys.motor_time_constant_down_s;
    case kRotorDragCoefficient:
      return p.crazys.rotor_drag_coefficient;
    default:
      return NAN;
  }
}

TEST(Identify, RecoversKnownParametersWithinOnePercentWithoutNoise) {
  const FlightRecord record = read_flight_record(perturbed_trace(), default_flight_columns());
  ASSERT_TRUE(record.has_commands);
  IdentifyOptions o = fit("mass,inertia,motor-time-constant,drag");
  o.stride = kCoverageStride;
  const IdentifyReport r = identify_plant(record, nominal(), o);
  EXPECT_TRUE(r.converged) << r.termination;
  ASSERT_EQ(r.parameters.size(), 7u);
  for (const FittedParameter& p : r.parameters) {
    const double truth = true_value(p.parameter);
    // Each started 10-30 % away.
    EXPECT_GT(std::abs(p.start / truth - 1.0), 0.09) << p.key;
    EXPECT_NEAR(p.value / truth, 1.0, 0.01) << p.key << " fitted " << p.value << " true " << truth;
    EXPECT_TRUE(p.identifiable) << p.key;
  }
  EXPECT_TRUE(r.unidentifiable.empty());
  EXPECT_TRUE(r.mismatch.empty()) << r.mismatch.front();
  EXPECT_GT(r.skipped_windows, 0);     // The take-off from the ground is left out.
  EXPECT_LT(r.residual_rms[0], 1e-6);  // m: the plant's own model predicts it exactly.
}

// Each window's prediction error, before and after the fit: a start plant 10-30 % off predicts
// the record worse than the fitted plant, window by window, and the fitted plant (the true one)
// predicts a noise-free record to its rounding; the windows are the fit's own, in time order.
TEST(Identify, ReportsEachWindowsPredictionErrorWithTheStartAndTheFittedPlant) {
  const FlightRecord record = read_flight_record(perturbed_trace(), default_flight_columns());
  IdentifyOptions o = fit("mass,inertia,motor-time-constant,drag");
  o.stride = kCoverageStride;
  const IdentifyReport r = identify_plant(record, nominal(), o);
  ASSERT_EQ(static_cast<int>(r.window_errors.size()), r.windows);
  int worse_at_start = 0;
  for (std::size_t k = 0; k < r.window_errors.size(); ++k) {
    const auto& w = r.window_errors[k];
    if (k > 0) {
      EXPECT_GT(w.time_s, r.window_errors[k - 1].time_s);
    }
    for (int g = 0; g < 4; ++g) {
      ASSERT_TRUE(std::isfinite(w.start[g]) && std::isfinite(w.fitted[g])) << k << " group " << g;
    }
    // Rotor speeds recorded and commanded: their group is fitted too.
    EXPECT_TRUE(std::isfinite(w.fitted[4]));
    EXPECT_LT(w.fitted[0], 1e-6) << "window at " << w.time_s << " s";
    if (w.start[3] > 10.0 * w.fitted[3]) ++worse_at_start;
  }
  // The body rates show a wrong inertia and motor lag within the window wherever the vehicle
  // manoeuvres; a window in steady hover may not.
  EXPECT_GT(worse_at_start, r.windows / 2) << worse_at_start << " of " << r.windows;
  // The same plant as the record's: the start's predictions are already the fitted ones'.
  const IdentifyReport same = identify_plant(record, perturbed(), o);
  for (const auto& w : same.window_errors) EXPECT_LT(w.start[0], 1e-6) << w.time_s;
}

// `clean` with the default sensor noise (crazyflie_sensor_noise(): position, velocity,
// attitude and Euler rates) drawn from `seed`; rotor speeds and commands as recorded.
FlightRecord with_sensor_noise(const FlightRecord& clean, std::uint64_t seed) {
  const OdometryNoise noise = crazyflie_sensor_noise();
  FlightRecord noisy = clean;
  std::mt19937_64 engine(seed);
  std::normal_distribution<double> normal;
  for (FlightSample& s : noisy.samples) {
    for (int i = 0; i < 3; ++i) {
      s.position_m[i] += noise.position_m * normal(engine);
      s.velocity_m_s[i] += noise.velocity_m_s * normal(engine);
      s.euler_rad[i] += noise.attitude_rad * normal(engine);
      s.euler_rate_rad_s[i] += noise.rate_rad_s * normal(engine);
    }
  }
  return noisy;
}

// Over seeds of the full default sensor noise, the 1.96-sigma intervals hold the true values
// about 95 % of the time: with each window's start state estimated (shooting nodes), the noisy
// start velocity no longer biases the inertia, and the covariance carries the nodes'
// uncertainty. Every third window (stride 63) keeps the test fast; the intervals widen with it.
// The motor time constants are fitted but not counted: the rotor speeds are recorded without
// noise, so their errors are at rounding and would pass for free. Two tests of three seeds
// each, each needing 13 of its 15 (mass, inertia x 3, drag) pairs: nominal 95 %, and 13 is the
// nearest below 87 %. Measured: 13 and 14 of 15; without the nodes Ixx is 3.4 times too large.
void expect_coverage(int first_seed, int last_seed) {
  const FlightRecord clean = read_flight_record(perturbed_trace(), default_flight_columns());
  IdentifyOptions o = fit("mass,inertia,motor-time-constant,drag");
  o.stride = kCoverageStride;
  int within = 0, total = 0;
  std::string table;
  for (int seed = first_seed; seed <= last_seed; ++seed) {
    const IdentifyReport r = identify_plant(with_sensor_noise(clean, seed), nominal(), o);
    ASSERT_TRUE(r.covariance_ok);
    EXPECT_TRUE(r.mismatch.empty()) << r.mismatch.front();  // The plant explains the record.
    for (int g = 0; g < 4; ++g) EXPECT_NEAR(r.residual_to_record_noise[g], 1.0, 0.1) << g;
    for (const FittedParameter& p : r.parameters) {
      const double error = p.value - true_value(p.parameter);
      table += fmt::format("seed {} {:<26} error {:+.2f} sigma, sigma {:.3g} of the value\n", seed,
                           p.key, error / p.std_dev, p.std_dev / std::abs(p.value));
      EXPECT_LT(p.std_dev / std::abs(p.value), 0.2) << p.key;  // Informative, not vacuous.
      if (p.parameter == kMotorTimeConstantUp || p.parameter == kMotorTimeConstantDown) continue;
      within += std::abs(error) <= 1.96 * p.std_dev;
      ++total;
    }
  }
  EXPECT_EQ(total, 15);
  EXPECT_GE(within, 13) << within << " of " << total << " within 1.96 sigma:\n" << table;
  std::printf("%d of %d within 1.96 sigma\n%s", within, total, table.c_str());
}

TEST(Identify, StandardDeviationsCoverTheErrorWithTheDefaultSensorNoiseSeeds1To3) {
  expect_coverage(1, 3);
}
TEST(Identify, StandardDeviationsCoverTheErrorWithTheDefaultSensorNoiseSeeds4To6) {
  expect_coverage(4, 6);
}

// Ceres orders the covariance by parameter index (the Subset manifold's tangent space), not by
// the order the fit names them: each parameter must get its own standard deviation either way.
TEST(Identify, EachParameterKeepsItsStandardDeviationInAnyOrderOfTheFit) {
  const FlightRecord record =
      with_sensor_noise(read_flight_record(perturbed_trace(), default_flight_columns()), 1);
  IdentifyOptions sorted, shuffled;
  sorted.fit = {kMass, kInertiaZz, kRotorDragCoefficient};
  shuffled.fit = {kRotorDragCoefficient, kMass, kInertiaZz};
  sorted.stride = shuffled.stride = 3 * kCoverageStride;  // 45 windows: enough, and fast.
  const IdentifyReport a = identify_plant(record, nominal(), sorted);
  const IdentifyReport b = identify_plant(record, nominal(), shuffled);
  ASSERT_TRUE(a.covariance_ok && b.covariance_ok);
  ASSERT_EQ(b.parameters.size(), 3u);
  for (std::size_t i = 0; i < b.parameters.size(); ++i) {
    EXPECT_EQ(b.parameters[i].parameter, shuffled.fit[i]);  // Reported in the order asked.
    const auto same = std::find_if(a.parameters.begin(), a.parameters.end(), [&](auto& p) {
      return p.parameter == b.parameters[i].parameter;
    });
    EXPECT_EQ(b.parameters[i].value, same->value) << same->key;
    EXPECT_EQ(b.parameters[i].std_dev, same->std_dev) << same->key;
  }
  IdentifyOptions twice;
  twice.fit = {kMass, kInertiaZz, kMass};
  try {
    identify_plant(record, nominal(), twice);
    ADD_FAILURE();
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "fit: mass is named twice");
  }
}

// Inertia and drag fitted while the mass and the motor lag are off too: the fit explains the
// flight with a wrong inertia, and its residuals are far above the noise the record shows (none
// here: its rounding and curvature). Reported as a mismatch, not as a fit.
TEST(Identify, ResidualsFarAboveTheRecordsNoiseAreAModelMismatch) {
  const FlightRecord record = read_flight_record(perturbed_trace(), default_flight_columns());
  IdentifyOptions o = fit("inertia,drag");
  o.stride = 3 * kCoverageStride;
  const IdentifyReport r = identify_plant(record, nominal(), o);
  EXPECT_GT(r.residual_to_record_noise[1], 10.0 * IdentifyReport::kMismatchRatio);
  ASSERT_FALSE(r.mismatch.empty());
  EXPECT_NE(r.mismatch.front().find("times the noise the record shows"), std::string::npos)
      << r.mismatch.front();
}

TEST(Identify, ValuesNoVehicleCouldHaveAreOutsideThePhysicalRange) {
  PlantParams p = nominal();
  EXPECT_TRUE(physical_range_problems(p, {kMass, kInertiaXx}).empty());
  p.vehicle.inertia_xx_kg_m2 = 2.34;  // kg m^2, on a 27 g vehicle of 46 mm arms.
  p.vehicle.mass_kg = 0.05;           // Its rotors lift 0.036 kg.
  const std::vector<std::string> problems = physical_range_problems(p, {kMass, kInertiaXx});
  ASSERT_EQ(problems.size(), 2u);
  EXPECT_NE(problems[0].find("inertia-xx = 2.34 kg m^2 is above mass x (2 arm-length)^2"),
            std::string::npos)
      << problems[0];
  EXPECT_NE(problems[1].find("the vehicle could not have flown the record"), std::string::npos)
      << problems[1];
  EXPECT_TRUE(physical_range_problems(p, {kRotorDragCoefficient}).empty());  // Not fitted.
}

// The progress hook sees every iteration of both solves, in order, and changes nothing in the fit.
TEST(Identify, ReportsEachIterationOfBothSolvesWithoutChangingTheFit) {
  const FlightRecord record = read_flight_record(perturbed_trace(), default_flight_columns());
  IdentifyOptions o = fit("mass,inertia-zz");
  o.stride = 3 * kCoverageStride;
  const IdentifyReport quiet = identify_plant(record, nominal(), o);
  std::vector<IdentifyProgress> seen;
  o.progress = [&](const IdentifyProgress& p) { seen.push_back(p); };
  const IdentifyReport watched = identify_plant(record, nominal(), o);
  ASSERT_FALSE(seen.empty());
  EXPECT_EQ(seen.front().solve, 1);
  EXPECT_EQ(seen.back().solve, 2);
  // Iterations 0 (the start) to the last of each solve: the report's count, less the two starts.
  EXPECT_EQ(static_cast<int>(seen.size()) - 2, watched.iterations);
  for (std::size_t i = 1; i < seen.size(); ++i) {
    if (seen[i].solve == seen[i - 1].solve) {
      EXPECT_EQ(seen[i].iteration, seen[i - 1].iteration + 1);
    }
    EXPECT_EQ(seen[i].max_iterations, o.max_iterations);
  }
  for (std::size_t k = 0; k < quiet.parameters.size(); ++k) {
    EXPECT_EQ(watched.parameters[k].value, quiet.parameters[k].value);
  }
  // A callback that throws (the Python module's, on Ctrl-C) ends the fit with its exception.
  struct Stop {};
  o.progress = [](const IdentifyProgress& p) {
    if (p.iteration == 1) throw Stop{};
  };
  EXPECT_THROW(identify_plant(record, nominal(), o), Stop);
}

TEST(Identify, NamesWhatTheFlightCannotIdentify) {
  // Mass, kF, the drag and rolling moment coefficients, the inertia and Ip scaled together move
  // nothing (every force over the mass, every torque over the inertia stays the same): with all
  // of them free the flight fixes only their ratios. (With the rotor drag held, CrazyS's large
  // drag tells the mass apart from kF: mass and kF alone are identifiable here.)
  const FlightRecord record = read_flight_record(perturbed_trace(), default_flight_columns());
  IdentifyOptions o = fit("mass,thrust-coefficient,drag,rolling-moment,inertia,rotor-inertia");
  o.stride = kCoverageStride;
  const IdentifyReport r = identify_plant(record, nominal(), o);
  ASSERT_FALSE(r.unidentifiable.empty());
  bool named = false;
  for (const std::string& s : r.unidentifiable) {
    named = named || (s.find("mass") != std::string::npos &&
                      s.find("thrust-coefficient") != std::string::npos);
  }
  EXPECT_TRUE(named) << r.unidentifiable.front();
}

TEST(Identify, ReadsAnyCsvThroughAColumnMapWithNonUniformTimes) {
  // Another logger's names, every other sample dropped after 6 s (2 ms steps there).
  const FlightRecord ours = read_flight_record(perturbed_trace(), default_flight_columns());
  const std::string path =
      (std::filesystem::temp_directory_path() / "identify_other_logger.csv").string();
  {
    AtomicFile file(path);
    std::ostream& out = file.stream();
    out << "# another logger\nt,px,py,pz,qx,qy,qz,r,p,yw,dr,dp,dy,m1,m2,m3,m4\n";
    for (std::size_t i = 0; i < ours.samples.size(); ++i) {
      const FlightSample& s = ours.samples[i];
      if (s.time_s > 6.0 && i % 2 == 1) continue;
      out << fmt::format("{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}\n", s.time_s,
                         s.position_m[0], s.position_m[1], s.position_m[2], s.velocity_m_s[0],
                         s.velocity_m_s[1], s.velocity_m_s[2], s.euler_rad[0], s.euler_rad[1],
                         s.euler_rad[2], s.euler_rate_rad_s[0], s.euler_rate_rad_s[1],
                         s.euler_rate_rad_s[2], s.rotor_speed_rad_s[0], s.rotor_speed_rad_s[1],
                         s.rotor_speed_rad_s[2], s.rotor_speed_rad_s[3]);
    }
    file.commit();
  }
  const FlightRecord other = read_flight_record(
      path, parse_column_map("time=t,x=px,y=py,z=pz,vx=qx,vy=qy,vz=qz,roll=r,pitch=p,yaw=yw,"
                             "roll_rate=dr,pitch_rate=dp,yaw_rate=dy,w1=m1,w2=m2,w3=m3,w4=m4"));
  EXPECT_FALSE(other.has_commands);
  // Without commands the rotor speeds drive the body (linear between samples): the inertia and
  // drag still come back, to the interpolation's accuracy.
  IdentifyOptions o = fit("mass,inertia,drag");
  o.stride = kCoverageStride;
  const IdentifyReport r = identify_plant(other, nominal(), o);
  for (const FittedParameter& p : r.parameters) {
    EXPECT_NEAR(p.value / true_value(p.parameter), 1.0, 0.02) << p.key;
  }
  // Without commands the motor lag is not identifiable: a clear error.
  try {
    identify_plant(other, nominal(), fit("motor-time-constant"));
    ADD_FAILURE();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("no rotor commands"), std::string::npos) << e.what();
  }
}

// A log of states and rotor commands without rotor speeds (their columns mapped to names the
// file does not have): the motor lag runs inside the fit from the commands, so its time
// constants come back with the rest.
TEST(Identify, RecoversTheMotorLagFromRotorCommandsAlone) {
  const FlightRecord record = read_flight_record(
      perturbed_trace(), parse_column_map("w1=absent,w2=absent,w3=absent,w4=absent"));
  ASSERT_TRUE(record.has_commands);
  ASSERT_FALSE(record.has_speeds);
  IdentifyOptions o = fit("mass,inertia,motor-time-constant,drag");
  o.stride = kCoverageStride;
  const IdentifyReport r = identify_plant(record, nominal(), o);
  EXPECT_TRUE(r.used_commands);
  EXPECT_GT(r.windows_without_history, 0);  // The first 0.75 s: no motor history yet.
  for (const FittedParameter& p : r.parameters) {
    EXPECT_NEAR(p.value / true_value(p.parameter), 1.0, 0.01) << p.key << " fitted " << p.value;
  }
  // Neither speeds nor commands: nothing drives the rotors, a clear error.
  try {
    read_flight_record(perturbed_trace(),
                       parse_column_map("w1=absent,w2=absent,w3=absent,w4=absent,w_cmd1=a,"
                                        "w_cmd2=b,w_cmd3=c,w_cmd4=d"));
    ADD_FAILURE();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("neither rotor speeds"), std::string::npos) << e.what();
  }
}

// The value of parameter k in `p`, for the parameters the inflow test fits.
double value_in(const PlantParams& p, PlantParameter k) {
  switch (k) {
    case kInflowDragCoefficient:
      return p.crazys.inflow_drag_coefficient;
    case kRotorDragCoefficient:
      return p.crazys.rotor_drag_coefficient;
    case kInertiaXx:
      return p.vehicle.inertia_xx_kg_m2;
    case kInertiaYy:
      return p.vehicle.inertia_yy_kg_m2;
    case kInertiaZz:
      return p.vehicle.inertia_zz_kg_m2;
    default:
      return NAN;
  }
}

// RotorPy's Crazyflie (plants/crazyflie.ini) with its inflow drag k_z: a fit started from a
// plant without it (k_z = 0, every other value right) finds it, with the rotor drag and the
// inertia fitted beside it, from the climbs and descents and the roll and pitch of an 8.5 s
// flight (kd 5: the published kd 1 diverges on this vehicle within 15 s).
TEST(Identify, RecoversTheInflowDragOfAPlantThatHasIt) {
  PlantParams crazyflie = nominal();
  crazyflie.vehicle.mass_kg = 0.03;
  crazyflie.vehicle.inertia_xx_kg_m2 = crazyflie.vehicle.inertia_yy_kg_m2 = 1.43e-5;
  crazyflie.vehicle.inertia_zz_kg_m2 = 2.89e-5;
  crazyflie.vehicle.arm_length_m = 0.043;
  crazyflie.vehicle.thrust_coefficient = 2.3e-8;
  crazyflie.vehicle.moment_coefficient_m = 7.8e-10 / 2.3e-8;
  crazyflie.vehicle.max_rotor_speed_rad_s = 2500;
  crazyflie.vehicle.gravity_m_s2 = crazyflie.crazys.gravity_m_s2 = 9.81;
  crazyflie.crazys.motor_time_constant_up_s = crazyflie.crazys.motor_time_constant_down_s = 0.072;
  crazyflie.crazys.rotor_drag_coefficient = 1.02506e-6;
  crazyflie.crazys.rolling_moment_coefficient = 0.0;
  crazyflie.crazys.rotor_height_m = 0.0;
  crazyflie.crazys.inflow_drag_coefficient = 7.553e-7;
  Gains gains = published_gains();
  gains.kd = 5.0;
  const FlightRecord record = read_flight_record(
      trace_file(crazyflie, "identify_inflow.csv", gains), default_flight_columns());
  PlantParams start = crazyflie;
  start.crazys.inflow_drag_coefficient = 0.0;
  IdentifyOptions o = fit("inflow-drag-coefficient,drag,inertia");
  o.stride = kCoverageStride;
  const IdentifyReport r = identify_plant(record, start, o);
  EXPECT_TRUE(r.converged) << r.termination;
  ASSERT_EQ(r.parameters.size(), 5u);
  for (const FittedParameter& p : r.parameters) {
    const double truth = value_in(crazyflie, p.parameter);
    EXPECT_NEAR(p.value / truth, 1.0, 0.01) << p.key << " fitted " << p.value << " true " << truth;
    EXPECT_TRUE(p.identifiable) << p.key;
  }
  EXPECT_EQ(r.parameters.front().key, std::string("inertia-xx"));
  EXPECT_EQ(r.plant.crazys.inflow_drag_coefficient, r.parameters[4].value);
  EXPECT_TRUE(r.mismatch.empty()) << r.mismatch.front();
  // The start plant without the term does not explain the record: k_z is in the record.
  EXPECT_GT(r.window_errors[r.window_errors.size() / 2].start[3],
            10.0 * r.window_errors[r.window_errors.size() / 2].fitted[3]);
}

// Ceres logs each residual block it cannot evaluate, with its values, through Google logging on
// stderr: a start plant of absurd inertia, whose predictions overflow, did so on every iteration.
// The report says what matters; stderr stays empty.
TEST(Identify, CeresLogsNothingOnAStartPlantItCannotEvaluate) {
  const FlightRecord record = read_flight_record(perturbed_trace(), default_flight_columns());
  PlantParams absurd = nominal();
  absurd.vehicle.inertia_xx_kg_m2 = absurd.vehicle.inertia_yy_kg_m2 = 1e-11;
  IdentifyOptions o = fit("mass,drag");
  o.stride = 3 * kCoverageStride;
  ::testing::internal::CaptureStderr();
  identify_plant(record, absurd, o);
  EXPECT_EQ(::testing::internal::GetCapturedStderr(), "");
}

// Nothing is read without bound: the header row must come within the first 64 KiB and no line may
// be longer, and a fit that would need more memory than allowed is refused before it starts.
TEST(Identify, BoundsWhatItReadsAndTheMemoryOfTheFit) {
  const auto dir = std::filesystem::temp_directory_path();
  auto expect_error = [](const std::string& path, const std::string& message) {
    try {
      read_flight_record(path, default_flight_columns());
      ADD_FAILURE() << path;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(message), std::string::npos) << e.what();
    }
  };
  const std::string comments = (dir / "identify_comments.csv").string();
  {
    std::ofstream out(comments);
    for (int i = 0; i < 2000; ++i) out << "# a comment line of some forty characters\n";
  }
  expect_error(comments, "has no header row (CSV, columns named) in its first 64 KiB");
  const std::string binary = (dir / "identify_binary.csv").string();
  std::ofstream(binary) << std::string(200 << 10, 'x');
  expect_error(binary, "has no header row (CSV, columns named) in its first 64 KiB");
  std::string head;
  {
    std::ifstream in(perturbed_trace());
    for (std::string line; std::getline(in, line) && head.find("\ntime_s,") == std::string::npos;)
      head += line + "\n";
  }
  const std::string long_row = (dir / "identify_long_row.csv").string();
  std::ofstream(long_row) << head << std::string(70 << 10, '1') << "\n";
  expect_error(long_row, "is longer than 64 KiB: not a CSV record");

  IdentifyOptions o = fit("mass");
  o.max_memory_mb = 10.0;
  try {
    identify_plant(read_flight_record(perturbed_trace(), default_flight_columns()), nominal(), o);
    ADD_FAILURE();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("MB, above the 10 MB allowed (--max-memory)"),
              std::string::npos)
        << e.what();
  }
}

TEST(Identify, AMissingColumnAndATooShortFlightAreClearErrors) {
  try {
    read_flight_record(perturbed_trace(), parse_column_map("vz=climb_rate"));
    ADD_FAILURE();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("no column 'climb_rate' (the vz)"), std::string::npos)
        << e.what();
    EXPECT_NE(std::string(e.what()).find("--columns vz=NAME"), std::string::npos);
  }
  FlightRecord record = read_flight_record(perturbed_trace(), default_flight_columns());
  record.samples.resize(400);  // The first 0.4 s: barely off the ground.
  try {
    identify_plant(record, nominal(), fit("mass,inertia,motor-time-constant,drag"));
    ADD_FAILURE();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("too short to identify 7 parameter(s)"), std::string::npos)
        << e.what();
  }
  EXPECT_THROW(parse_fit_list("mass,wingspan"), std::invalid_argument);
  EXPECT_THROW(parse_column_map("height=h"), std::invalid_argument);
}

}  // namespace
}  // namespace quadtune
