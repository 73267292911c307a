// quadtune sweep: grid parsing and spacing, the points it flies, the rows it writes, and the
// same table on any number of threads, through the library and through the binary.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <gtest/gtest.h>

#include "io/flight_options.h"
#include "io/plant_file.h"
#include "sweep/sweep_grid.h"
#include "sweep/sweep_table.h"
#include "io/usage_error.h"
#include "core/trajectory_spec.h"
#include "tests/run_quadtune.h"

namespace quadtune {
namespace {

// A 3 s flight (a 0.5 m step in x at hover height) keeps the flown tests fast.
SweepPoint short_flight_base() {
  SweepPoint p{published_gains(), {}, {}};
  p.scenario.disturbances.noise = crazyflie_sensor_noise();
  p.options.hold_s = 1.0;
  return p;
}

FlightCommon short_flight_common() {
  FlightCommon c;
  c.trajectory = QuinticTrajectory({{0.0, {0, 0, 1}}, {2.0, {0.5, 0, 1}}});
  return c;
}

SweepSettings settings_for(const std::vector<std::string>& vary,
                           const std::vector<std::string>& logs = {}) {
  SweepSettings s;
  s.grid = SweepGrid(vary, logs);
  s.base = short_flight_base();
  s.common = short_flight_common();
  return s;
}

TEST(SweepGrid, LinearRangeEndsExactlyAndReadsWell) {
  const SweepAxis a = parse_axis("kd=0:1:11", false);
  ASSERT_EQ(a.size(), 11u);
  EXPECT_EQ(a.values.front(), 0.0);
  EXPECT_EQ(a.values.back(), 1.0);
  EXPECT_EQ(a.values[3], 0.3);  // Not 0.30000000000000004.
  EXPECT_EQ(a.labels[3], "0.3");
  EXPECT_EQ(a.column, "kd");
}

TEST(SweepGrid, LogRangeHasAConstantRatio) {
  const SweepAxis a = parse_axis("b1=0.01:100:9", true);
  ASSERT_EQ(a.size(), 9u);
  EXPECT_EQ(a.values.front(), 0.01);
  EXPECT_EQ(a.values.back(), 100.0);
  EXPECT_EQ(a.values[4], 1.0);  // The geometric middle.
  for (std::size_t i = 1; i < a.size(); ++i) {
    EXPECT_NEAR(a.values[i] / a.values[i - 1], std::sqrt(10.0), 1e-10) << i;
  }
}

TEST(SweepGrid, ListsSingleValuesAndTiedVariables) {
  const SweepAxis list = parse_axis("control-rate=1000,500,250,100", false);
  EXPECT_EQ(list.values, (std::vector<double>{1000, 500, 250, 100}));
  const SweepAxis one = parse_axis("wind-x=0.1", false);
  EXPECT_EQ(one.values, (std::vector<double>{0.1}));

  const SweepAxis tied = parse_axis("b2+b3=0.5:2:2", false);
  EXPECT_EQ(tied.column, "b2+b3");
  SweepPoint p = short_flight_base();
  tied.apply(1, p);
  EXPECT_EQ(p.gains.b[1], 2.0);
  EXPECT_EQ(p.gains.b[2], 2.0);
  EXPECT_EQ(p.gains.b[0], 1.0);  // Untouched.
}

TEST(SweepGrid, EveryFlightVariableSetsItsField) {
  SweepPoint p = short_flight_base();
  for (const char* name : {"mass-scale", "inertia-scale", "thrust-coefficient-scale",
                           "moment-coefficient-scale", "motor-time-constant-scale", "wind-x",
                           "wind-y", "gust-intensity", "noise-position", "control-rate"}) {
    ASSERT_NE(find_sweep_variable(name), nullptr) << name;
  }
  find_sweep_variable("mass-scale")->set(p, 0.7);
  find_sweep_variable("wind-y")->set(p, 0.2);
  find_sweep_variable("control-rate")->set(p, 250);
  find_sweep_variable("control-delay")->set(p, 3);
  find_sweep_variable("noise-rate")->set(p, 0.01);
  EXPECT_EQ(p.scenario.mismatch.mass_scale, 0.7);
  EXPECT_EQ(p.scenario.disturbances.wind.mean_m_s.y(), 0.2);
  EXPECT_EQ(p.options.control_rate_hz, 250.0);
  EXPECT_EQ(p.scenario.disturbances.control_delay_steps, 3);
  EXPECT_EQ(p.scenario.disturbances.noise.rate_rad_s, 0.01);
}

TEST(SweepGrid, EveryExtraGainOfEveryLawIsAnAxisThatSetsOnlyItself) {
  int count = 0;
  for (const ControllerKind kind : all_controller_kinds()) {
    const auto specs = extra_gain_specs(kind);
    for (std::size_t i = 0; i < specs.size(); ++i, ++count) {
      const std::string name(specs[i].name);
      const SweepVariable* v = find_sweep_variable(name);
      ASSERT_NE(v, nullptr) << name;
      EXPECT_EQ(v->controller, kind) << name;
      EXPECT_EQ(v->extra_gain, &specs[i]) << name;
      SweepPoint p = short_flight_base();
      p.gains = default_gains(kind);
      const Gains before = p.gains;
      const SweepAxis axis = parse_axis(name + "=0.125", false);
      axis.apply(0, p);
      for (std::size_t k = 0; k < specs.size(); ++k) {
        EXPECT_EQ(p.gains.extra[k], k == i ? 0.125 : before.extra[k]) << name << " set " << k;
      }
      EXPECT_EQ(p.gains.to_array(), before.to_array()) << name;
      EXPECT_EQ(p.gains.controller, kind);
    }
  }
  EXPECT_EQ(count, 18 + 8 + 4);  // sigmoid, super-twisting, smooth.

  const SweepAxis tied = parse_axis("beta2+beta3=20,40", false);
  SweepPoint p = short_flight_base();
  p.gains = default_gains(ControllerKind::kSuperTwisting);
  tied.apply(1, p);
  EXPECT_EQ(p.gains.extra[5], 40.0);  // beta2
  EXPECT_EQ(p.gains.extra[6], 40.0);  // beta3
  EXPECT_EQ(p.gains.extra[4], 1.0);   // beta1, untouched.

  const SweepGrid grid({"alpha1=1,2,3", "kd=1,2"}, {});
  ASSERT_TRUE(grid.varied_controller().has_value());
  EXPECT_EQ(*grid.varied_controller(), ControllerKind::kSuperTwisting);
  EXPECT_FALSE(SweepGrid({"kd=1,2"}, {}).varied_controller().has_value());
  try {
    parse_axis("alpha5=1", false);
    ADD_FAILURE() << "alpha5 is no gain";
  } catch (const UsageError& e) {
    EXPECT_NE(std::string(e.what()).find("did you mean 'alpha1'"), std::string::npos) << e.what();
  }
}

TEST(SweepGrid, GainSetsAndPlantsAreAxesToo) {
  const SweepGrid grid({"gains=published,public_90_10", "plant=design,crazys", "kd=2,3"}, {});
  ASSERT_EQ(grid.size(), 8u);
  // The last axis changes fastest.
  EXPECT_EQ(grid.coordinates(1), (std::vector<std::size_t>{0, 0, 1}));
  EXPECT_EQ(grid.coordinates(6), (std::vector<std::size_t>{1, 1, 0}));
  const SweepPoint p = grid.point(7, short_flight_base());
  EXPECT_EQ(p.gains.kp, 90.0);  // From the set...
  EXPECT_EQ(p.gains.kd, 3.0);   // ...refined by the kd axis, whatever the axis order.
  EXPECT_EQ(p.scenario.plant, PlantKind::kCrazyS);
  EXPECT_EQ(grid.point(0, short_flight_base()).scenario.plant, PlantKind::kDesign);
}

TEST(SweepGrid, TrajectoriesAreAnAxisOfSpecsWithLabels) {
  const SweepAxis a =
      parse_axis("trajectory=handout,step:dx=1:duration=4,fast=handout:time-scale=0.5", false);
  EXPECT_EQ(a.kind, SweepAxis::Kind::kTrajectory);
  EXPECT_EQ(a.column, "trajectory");
  EXPECT_EQ(a.labels, (std::vector<std::string>{"handout", "step:dx=1:duration=4", "fast"}));
  ASSERT_EQ(a.trajectories.size(), 3u);
  EXPECT_TRUE(same_waypoints(a.trajectories[0], default_trajectory()));
  EXPECT_TRUE(same_waypoints(a.trajectories[1], trajectory_from_spec("step:dx=1:duration=4")));
  EXPECT_EQ(a.trajectories[2].end_time(), 32.5);
  SweepPoint p = short_flight_base();
  EXPECT_EQ(p.trajectory, nullptr);
  a.apply(2, p);
  EXPECT_EQ(p.trajectory, &a.trajectories[2]);

  const SweepAxis scale = parse_axis("time-scale=0.5:1:6", false);
  EXPECT_EQ(scale.values, (std::vector<double>{0.5, 0.6, 0.7, 0.8, 0.9, 1.0}));
  scale.apply(1, p);
  EXPECT_EQ(p.time_scale, 0.6);
  EXPECT_EQ(p.trajectory, &a.trajectories[2]);  // Scaled, not replaced.
}

TEST(SweepGrid, BadSpecsAreOneLineUsageErrors) {
  struct Case {
    std::vector<std::string> vary, logs;
    std::string expect;
  };
  for (const Case& c : std::initializer_list<Case>{
           {{"kdd=1:2:3"}, {}, "unknown variable 'kdd' (did you mean 'kd'?)"},
           {{"mass-scal=0.7:1.3:7"}, {}, "did you mean 'mass-scale'"},
           {{"kd=5:1:3"}, {}, "lo = 5 is above hi = 1"},
           {{"kd=1:5:0"}, {}, "n = 0: must be at least 1"},
           {{"kd=1:5:-2"}, {}, "must be at least 1"},
           {{"kd=1:5:100000"}, {}, "at most 10000 points per axis"},
           {{"kd=1:5:2.5"}, {}, "whole number of points"},
           {{"kd=1:inf:3"}, {}, "'inf' is not finite"},
           {{"kd=nan"}, {}, "'nan' is not finite"},
           {{"kd=1:x:3"}, {}, "'x' is not a number"},
           {{"kd=1:5:1"}, {}, "n = 1 with lo < hi"},
           {{"kd=0:5:3"}, {"kd"}, "--log needs lo > 0"},
           {{"kd=1,2,3"}, {"kd"}, "--log applies to a lo:hi:n range"},
           {{"kd=1:2"}, {}, "three fields"},
           {{"kd"}, {}, "expected NAME=lo:hi:n"},
           {{"kd="}, {}, "no values"},
           {{"control-delay=0:3:3"}, {}, "control-delay takes whole numbers"},
           {{"kd=1:2:2", "kd=3"}, {}, "already varied"},
           {{"b2+b3=1:2:2", "b3=1"}, {}, "already varied"},
           {{"b2+b2=1:2:2"}, {}, "named twice"},
           {{"kd=1:2:2"}, {"kp"}, "option 'log' = 'kp': no --vary axis varies 'kp'"},
           {{"gains=published,nosuchset"}, {}, "neither a public set"},
           {{"plant=gazebo"}, {}, "plant 'gazebo' is not a preset (crazys, design, crazyflie"},
           {{"plant=no/such.ini"}, {}, "plant 'no/such.ini' is not a preset"},
           {{"plant=label="}, {}, "write LABEL=FILE"},
           {{"trajectory=handout,circel"},
            {},
            "trajectory 'circel': unknown trajectory 'circel' (did you mean 'circle'?)"},
           {{"trajectory=fast="}, {}, "'fast=': write SPEC or LABEL=SPEC"},
           {{"trajectory=circle:radius=0"}, {}, "circle key 'radius' = '0': must be a number"},
           {{"trajectory+kd=1"}, {}, "'trajectory' cannot be tied"},
           {{"trajectory=handout", "trajectory=step"}, {}, "already varied"},
           {{"trajectory=handout"}, {"trajectory"}, "--log does not apply to the trajectory axis"},
           {{"time-scal=1,2"}, {}, "did you mean 'time-scale'"},
           {{}, {}, "option 'vary' is required"},
       }) {
    try {
      SweepGrid grid(c.vary, c.logs);
      ADD_FAILURE() << "no error for " << (c.vary.empty() ? "" : c.vary[0]);
    } catch (const UsageError& e) {
      const std::string message = e.what();
      EXPECT_NE(message.find(c.expect), std::string::npos) << message;
      EXPECT_EQ(message.find('\n'), std::string::npos) << message;
    }
  }
}

TEST(SweepTable, InvalidPointsAndOversizedSweepsAreRefusedBeforeFlying) {
  SweepSettings s = settings_for({"control-rate=1000,700"});
  try {
    validate_sweep(s);
    ADD_FAILURE() << "700 Hz is not a whole number of 1 ms steps";
  } catch (const UsageError& e) {
    EXPECT_NE(std::string(e.what()).find("sweep point 1 (control-rate = 700)"), std::string::npos)
        << e.what();
  }
  s = settings_for({"kd=1:2:1000", "kp=1:2:1000"});
  EXPECT_THROW(validate_sweep(s), UsageError);
}

TEST(SweepTable, AGainOfAnotherLawIsAUsageErrorNamingBothLawsAndTheAllowedNames) {
  struct Case {
    ControllerKind base;
    std::vector<std::string> vary;
    std::vector<std::string> expect;
  };
  for (const Case& c : std::initializer_list<Case>{
           {ControllerKind::kSeed,
            {"alpha1=1,2,3"},
            {"option 'vary' = 'alpha1=1,2,3': alpha1 is a gain of the super-twisting controller, "
             "not of the seed controller; the seed controller has no gains beyond the 14"}},
           {ControllerKind::kSigmoid,
            {"kd=1", "eps2+eps3=0.1"},
            {"eps2 is a gain of the smooth controller, not of the sigmoid controller",
             "the sigmoid controller's own gains are tl1, pl1, ta1, pa1, tf1, pf1, tl2,"}},
           {ControllerKind::kSmooth,
            {"tl1=0.1"},
            {"tl1 is a gain of the sigmoid controller, not of the smooth controller; the smooth "
             "controller's own gains are eps1, eps2, eps3, eps4"}},
           // A gains axis sets the law per point: the published set is the seed's.
           {ControllerKind::kSuperTwisting,
            {"gains=published", "beta1=2"},
            {"option 'vary' = 'beta1=2' at sweep point 0 (gains = published, beta1 = 2): beta1 "
             "is a gain of the super-twisting controller, not of the seed controller",
             "the seed controller has no gains beyond the 14"}},
           // The 14 gains' checks hold for the extra ones: a scale is not negative.
           {ControllerKind::kSuperTwisting,
            {"alpha2=1,-1"},
            {"sweep point 1 (alpha2 = -1): gain alpha2 = -1 of the super-twisting controller"}},
       }) {
    SweepSettings s = settings_for(c.vary);
    s.base.gains = default_gains(c.base);
    try {
      validate_sweep(s);
      ADD_FAILURE() << "no error for " << c.vary.back();
    } catch (const UsageError& e) {
      for (const std::string& piece : c.expect) {
        EXPECT_NE(std::string(e.what()).find(piece), std::string::npos) << e.what();
      }
    }
  }
  // The sigmoid's offsets take either sign.
  SweepSettings s = settings_for({"pl2=-0.5,0.5"});
  s.base.gains = default_gains(ControllerKind::kSigmoid);
  EXPECT_NO_THROW(validate_sweep(s));
}

TEST(SweepTable, AnExtraGainAxisFliesItsValuesAndTheTableShowsTheLawsGains) {
  SweepSettings s = settings_for({"alpha2+alpha3=0,30"});
  s.base.gains = default_gains(ControllerKind::kSuperTwisting);
  validate_sweep(s);
  const std::vector<SweepRow> rows = fly_sweep(s, 2);
  ASSERT_EQ(rows.size(), 2u);
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const SweepPoint p = s.grid.point(i, s.base);
    EXPECT_EQ(p.gains.extra[1], i == 0 ? 0.0 : 30.0);
    EXPECT_EQ(rows[i].gains, p.gains);
    const RolloutResult one =
        fly({s.common.model, p.gains, s.common.trajectory, p.scenario, p.options, s.common.crazys});
    EXPECT_EQ(rows[i].metrics.rms_position_error_m, one.metrics.rms_position_error_m);
    EXPECT_EQ(rows[i].metrics.chattering_rad_s2, one.metrics.chattering_rad_s2);
  }
  // The gain reaches the law: ten times the default alpha flies another flight.
  EXPECT_NE(rows[0].metrics.chattering_rad_s2, rows[1].metrics.chattering_rad_s2);

  const std::string csv = sweep_csv(s, rows, {});
  EXPECT_NE(csv.find(",gain_b4,gain_alpha1,gain_alpha2,gain_alpha3,gain_alpha4,gain_beta1,"
                     "gain_beta2,gain_beta3,gain_beta4\n"),
            std::string::npos)
      << csv;
  // Row 1: the 14 published gains end with b4 = 1, then alpha 1, 30, 30, 1 and beta 1, 10, 10, 1.
  EXPECT_NE(csv.find(",1,1,30,30,1,1,10,10,1\n"), std::string::npos) << csv;
}

TEST(SweepTable, TheLawsGainsAreColumnsWhenEveryPointFliesIt) {
  const std::string seed_header = "gain_b1,gain_b2,gain_b3,gain_b4\n";
  SweepSettings s = settings_for({"kd=1"});
  const auto header = [&] { return fmt::format("{}", fmt::join(sweep_columns(s), ",")) + "\n"; };
  EXPECT_FALSE(table_controller(s).has_value());
  EXPECT_TRUE(header().ends_with(seed_header)) << header();  // The seed's tables as they were.
  s.base.gains = default_gains(ControllerKind::kSmooth);
  ASSERT_TRUE(table_controller(s).has_value());
  EXPECT_TRUE(header().ends_with("gain_b4,gain_eps1,gain_eps2,gain_eps3,gain_eps4\n")) << header();
  // A gains axis may mix laws (tune's validation: its best against the published set), so its
  // table keeps the 14 columns...
  s.grid = SweepGrid({"gains=published", "kd=1"}, {});
  EXPECT_FALSE(table_controller(s).has_value());
  EXPECT_TRUE(header().ends_with(seed_header)) << header();
  // ...unless an axis varies a law's own gain, which every point then flies.
  s.grid = SweepGrid({"gains=published", "eps4=1"}, {});
  EXPECT_EQ(table_controller(s), ControllerKind::kSmooth);
}

TEST(SweepTable, AggregatedScenariosMatchTheTunersAggregate) {
  std::vector<CostTerms> per = {
      {1, 0, 0, 0, 0, 0}, {3, 0, 0, 0, 0, 0}, {2, 0, 0, 0, 0, 0}, {3, 1, 0, 0, 0, 0}};
  EXPECT_EQ(aggregated_scenarios(per, Aggregate::kMean, 0.25), (std::vector<int>{0, 1, 2, 3}));
  EXPECT_EQ(aggregated_scenarios(per, Aggregate::kWorst, 0.25), (std::vector<int>{3}));
  EXPECT_EQ(aggregated_scenarios(per, Aggregate::kCvar, 0.5), (std::vector<int>{3, 1}));
  for (const Aggregate how : {Aggregate::kMean, Aggregate::kWorst, Aggregate::kCvar}) {
    const std::vector<int> used = aggregated_scenarios(per, how, 0.5);
    double sum = 0;
    for (const int s : used) sum += per[s].total();
    EXPECT_DOUBLE_EQ(aggregate(per, how, 0.5, CostWeights{}).total(), sum / used.size())
        << to_string(how);
  }
}

// A plant axis takes the presets and plant files: each point flies that plant (its dynamics and
// parameters), the controller's model unchanged, as simulate --plant NAME would.
TEST(SweepTable, APlantAxisFliesPresetsAndPlantFiles) {
  const std::string file =
      (std::filesystem::temp_directory_path() / "sweep_test_crazyflie.ini").string();
  std::ofstream(file) << plant_preset_text("crazyflie");
  const SweepSettings s =
      settings_for({"plant=crazys,design,crazyflie,crazys-multibody,mine=" + file});
  ASSERT_EQ(s.grid.axes()[0].labels.back(), "mine");
  const std::vector<SweepRow> rows = fly_sweep(s, 2);
  ASSERT_EQ(rows.size(), 5u);
  const char* presets[] = {"crazys", "design", "crazyflie", "crazys-multibody", "crazyflie"};
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const PlantDescription plant = plant_preset(presets[i]);
    Scenario scenario = s.grid.point(i, s.base).scenario;
    EXPECT_EQ(scenario.plant, plant.dynamics);
    const RolloutResult one = fly({s.common.model, s.base.gains, s.common.trajectory, scenario,
                                   s.base.options, plant.crazys, plant.vehicle});
    EXPECT_EQ(rows[i].metrics.rms_position_error_m, one.metrics.rms_position_error_m) << presets[i];
  }
  // The presets differ: crazyflie's rotor drag is a hundredth of crazys'.
  EXPECT_NE(rows[0].metrics.rms_position_error_m, rows[2].metrics.rms_position_error_m);
  EXPECT_EQ(rows[2].metrics.rms_position_error_m, rows[4].metrics.rms_position_error_m);
}

TEST(SweepTable, RowsAreTheFlightsSimulateWouldFly) {
  const SweepSettings s = settings_for({"kd=1,5", "plant=design"});
  const std::vector<SweepRow> rows = fly_sweep(s, 2);
  ASSERT_EQ(rows.size(), 2u);
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const SweepPoint p = s.grid.point(i, s.base);
    const RolloutResult one =
        fly({s.common.model, p.gains, s.common.trajectory, p.scenario, p.options, s.common.crazys});
    EXPECT_EQ(rows[i].status, one.status);
    EXPECT_EQ(rows[i].metrics.rms_position_error_m, one.metrics.rms_position_error_m);
    EXPECT_EQ(rows[i].cost.total(), cost_terms(one, s.weights).total());
    EXPECT_EQ(rows[i].gains, p.gains);
    EXPECT_EQ(rows[i].failed_flights, one.status == RolloutStatus::kOk ? 0 : 1);
  }
  // kd = 5 tracks the design model to a few millimetres through the odometry noise.
  EXPECT_EQ(rows[1].status, RolloutStatus::kOk);
  EXPECT_LT(rows[1].metrics.rms_position_error_m, 0.01);
}

TEST(SweepTable, ScenariosAggregateAndCountFailures) {
  SweepSettings s = settings_for({"mass-scale=1,1.6"});
  s.scenarios.count = 3;
  s.scenarios.aggregate = Aggregate::kWorst;
  const std::vector<SweepRow> rows = fly_sweep(s, 2);
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[0].failed_flights, 0);
  EXPECT_EQ(rows[0].status, RolloutStatus::kOk);
  // 1.6 x the mass needs more thrust than the rotors have: every scenario falls.
  EXPECT_EQ(rows[1].failed_flights, 3);
  EXPECT_NE(rows[1].status, RolloutStatus::kOk);
  EXPECT_GT(rows[1].cost.failure, 100.0);
  // The worst scenario's metrics go with the worst cost.
  std::vector<CostTerms> per;
  std::vector<RolloutResult> flights;
  for (const FlightCase& f : point_flights(s, 0)) {
    flights.push_back(fly(
        {s.common.model, f.gains, s.common.trajectory, f.scenario, f.options, s.common.crazys}));
    per.push_back(cost_terms(flights.back(), s.weights));
  }
  const int worst = aggregated_scenarios(per, Aggregate::kWorst, 0.25).front();
  EXPECT_EQ(rows[0].metrics.rms_position_error_m, flights[worst].metrics.rms_position_error_m);
  EXPECT_EQ(rows[0].cost.total(), per[worst].total());
}

TEST(SweepTable, PerScenarioRowsAreTheSingleFlights) {
  SweepSettings s = settings_for({"kd=1,2"});
  s.scenarios.count = 3;
  const std::vector<SweepRow> points = fly_sweep(s, 2);
  s.per_scenario = true;
  const std::vector<SweepRow> flights = fly_sweep(s, 2);
  ASSERT_EQ(flights.size(), 6u);
  for (std::size_t p = 0; p < 2; ++p) {
    double sum = 0;
    for (int k = 0; k < 3; ++k) {
      const SweepRow& f = flights[3 * p + k];
      EXPECT_EQ(f.scenario_index, k);
      EXPECT_EQ(f.scenario.seed, point_flights(s, p)[k].scenario.seed);
      sum += f.cost.total();
    }
    EXPECT_DOUBLE_EQ(points[p].cost.total(), sum / 3);  // The mean of its flights.
  }
  const std::string csv = sweep_csv(s, flights, {});
  EXPECT_EQ(csv.rfind("point,kd,scenario,scenario_kind,scenario_mass_scale,", 0), 0u) << csv;
  EXPECT_NE(csv.find("\n1,2,2,"), std::string::npos) << csv;  // Point 1, kd 2, scenario 2.
}

TEST(SweepTable, SameTableOnOneAndTwoThreads) {
  SweepSettings s = settings_for({"kd=0.5:8:3", "wind-x=0:0.1:2"}, {"kd"});
  s.scenarios.count = 2;
  s.base.scenario.disturbances.wind.gust_intensity_m_s = 0.02;
  const std::string one = sweep_csv(s, fly_sweep(s, 1), {"test"});
  const std::string two = sweep_csv(s, fly_sweep(s, 2), {"test"});
  EXPECT_EQ(one, two);
  EXPECT_EQ(std::count(one.begin(), one.end(), '\n'), 1 + 1 + 6);
}

// Every point flies its own trajectory: with the trajectory the fastest axis, neighbours differ
// in trajectory (the batch groups them for lanes), and each row is the lone flight of its
// trajectory, bit for bit, on one thread or two.
TEST(SweepTable, ATrajectoryAxisFliesEachPointOnItsOwnTrajectory) {
  SweepSettings s = settings_for({"kd=1,3",
                                  "trajectory=up=step:dx=0:takeoff=3:duration=1:settle=0,"
                                  "step:dx=0.3:takeoff=3:duration=1.5:settle=0,"
                                  "turn=step:dx=0:yaw=1:takeoff=3:duration=1:settle=0"});
  s.scenarios.count = 2;
  validate_sweep(s);
  const std::vector<SweepRow> rows = fly_sweep(s, 2);
  ASSERT_EQ(rows.size(), 6u);
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const std::vector<FlightCase> flights = point_flights(s, i);
    const SweepPoint p = s.grid.point(i, s.base);
    ASSERT_NE(p.trajectory, nullptr);
    std::vector<RolloutResult> alone;
    for (const FlightCase& f : flights) {
      ASSERT_NE(f.trajectory, nullptr);
      EXPECT_TRUE(same_waypoints(*f.trajectory, *p.trajectory));
      alone.push_back(
          fly({s.common.model, f.gains, *p.trajectory, f.scenario, f.options, s.common.crazys}));
    }
    const SweepRow one = combine_point(p.gains, alone, s.weights, s.scenarios.aggregate, 1.0);
    EXPECT_EQ(rows[i].metrics.rms_position_error_m, one.metrics.rms_position_error_m) << i;
    EXPECT_EQ(rows[i].metrics.rms_yaw_error_rad, one.metrics.rms_yaw_error_rad) << i;
    EXPECT_EQ(rows[i].metrics.flown_time_s, one.metrics.flown_time_s) << i;
    EXPECT_EQ(rows[i].cost.total(), one.cost.total()) << i;
  }
  // The turn shows in the heading error, the move in the flight time.
  EXPECT_GT(rows[2].metrics.rms_yaw_error_rad, rows[0].metrics.rms_yaw_error_rad);
  EXPECT_EQ(rows[1].metrics.flown_time_s, 5.5);
  EXPECT_EQ(sweep_csv(s, fly_sweep(s, 1), {}), sweep_csv(s, rows, {}));
  const std::string csv = sweep_csv(s, rows, {});
  EXPECT_NE(csv.find("\n1,1,step:dx=0.3:takeoff=3:duration=1.5:settle=0,ok,"), std::string::npos)
      << csv;
  EXPECT_NE(csv.find("\n5,3,turn,"), std::string::npos) << csv;
}

TEST(SweepTable, ATimeScaleAxisScalesEachPointsTrajectory) {
  SweepSettings s = settings_for({"time-scale=1,0.5,2"});
  s.base.scenario.disturbances.noise = {};
  const std::vector<SweepRow> rows = fly_sweep(s, 2);
  ASSERT_EQ(rows.size(), 3u);
  EXPECT_TRUE(point_flights(s, 0).front().trajectory == nullptr);  // The sweep's own.
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const SweepPoint p = s.grid.point(i, s.base);
    const QuinticTrajectory t = time_scaled(s.common.trajectory, p.time_scale);
    const RolloutResult one =
        fly({s.common.model, p.gains, t, p.scenario, p.options, s.common.crazys});
    EXPECT_EQ(rows[i].metrics.rms_position_error_m, one.metrics.rms_position_error_m) << i;
    EXPECT_EQ(rows[i].metrics.flown_time_s, 2.0 * p.time_scale + 1.0) << i;
  }
  // Faster is harder to track.
  EXPECT_GT(rows[1].metrics.rms_position_error_m, rows[0].metrics.rms_position_error_m);
  EXPECT_LT(rows[2].metrics.rms_position_error_m, rows[0].metrics.rms_position_error_m);

  // A scale out of --time-scale's range, or one that makes a flight longer than an hour, is
  // refused before any flying.
  try {
    validate_sweep(settings_for({"time-scale=1,0.001"}));
    ADD_FAILURE() << "time-scale 0.001";
  } catch (const UsageError& e) {
    EXPECT_NE(std::string(e.what()).find("sweep point 1 (time-scale = 0.001): time-scale = 0.001: "
                                         "must be in [0.01, 100]"),
              std::string::npos)
        << e.what();
  }
  SweepSettings long_flight = settings_for({"time-scale=1,10"});
  long_flight.base.options.hold_s = 3590.0;
  try {
    validate_sweep(long_flight);
    ADD_FAILURE() << "a 3610 s flight";
  } catch (const UsageError& e) {
    EXPECT_NE(std::string(e.what()).find("sweep point 1 (time-scale = 10): the flight, last "
                                         "waypoint at 20 s plus the hold of 3590 s, must be at "
                                         "most 3600 s"),
              std::string::npos)
        << e.what();
  }
}

// fly_flights groups flights by trajectory for the lanes and returns each in its own slot.
TEST(BatchFlights, FlightsOfMixedTrajectoriesComeBackInTheirOwnSlots) {
  const FlightCommon common = short_flight_common();
  const auto up = std::make_shared<const QuinticTrajectory>(
      QuinticTrajectory({{0.0, {0, 0, 0}}, {1.5, {0, 0, 0.8}}}));
  const auto same_as_common = std::make_shared<const QuinticTrajectory>(common.trajectory);
  std::vector<FlightCase> flights;
  for (int i = 0; i < 9; ++i) {
    FlightCase f{published_gains(), {}, {}, nullptr};
    f.options.hold_s = 0.5;
    f.gains.kd = 1.0 + 0.25 * i;
    f.trajectory = i % 3 == 0 ? nullptr : i % 3 == 1 ? up : same_as_common;
    flights.push_back(f);
  }
  const std::vector<RolloutResult> results = fly_flights(common, flights, 2);
  for (std::size_t i = 0; i < flights.size(); ++i) {
    const FlightCase& f = flights[i];
    const RolloutResult one =
        fly({common.model, f.gains, f.trajectory ? *f.trajectory : common.trajectory, f.scenario,
             f.options, common.crazys});
    EXPECT_EQ(results[i].metrics.rms_position_error_m, one.metrics.rms_position_error_m) << i;
    EXPECT_EQ(results[i].metrics.flown_time_s, one.metrics.flown_time_s) << i;
  }
}

// --- Through the binary --------------------------------------------------------------------

using quadtune::testing::CommandResult;

CommandResult quadtune(const std::string& args) { return quadtune::testing::run_quadtune(args); }

std::string read_file(const std::filesystem::path& path) {
  return quadtune::testing::read_file_bytes(path);
}

constexpr const char* kShortFlight = "--waypoints '0,0,0,1; 2,0.5,0,1' --hold 1";

TEST(SweepCli, WritesTheSameCsvOnOneAndTwoThreads) {
  const auto dir = std::filesystem::temp_directory_path() / "quadtune_sweep_test";
  std::filesystem::remove_all(dir);
  const std::string out = (dir / "sub" / "sweep.csv").string();
  const std::string args = std::string("sweep ") + kShortFlight +
                           " --vary kd=1:4:2 --vary b2+b3=0.5,1 --scenarios 2 --out " + out +
                           " --comment 'regenerate: by hand'";
  const CommandResult one = quadtune(args + " --threads 1");
  ASSERT_EQ(one.exit_code, 0) << one.out;
  const std::string first = read_file(out);
  // The same table replaced: --overwrite, like --threads, is not recorded in it.
  const CommandResult two = quadtune(args + " --threads=2 --overwrite");
  ASSERT_EQ(two.exit_code, 0) << two.out;
  EXPECT_EQ(first, read_file(out));
  EXPECT_NE(one.out.find("swept 4 points x 2 scenarios = 8 flights"), std::string::npos) << one.out;

  EXPECT_EQ(first.rfind("# command: quadtune sweep --waypoints", 0), 0u) << first;
  EXPECT_EQ(first.find("threads"), std::string::npos);
  EXPECT_NE(first.find("\n# revision "), std::string::npos);
  EXPECT_NE(first.find("\n# seed 0, plant crazys"), std::string::npos);
  EXPECT_NE(first.find("\n# config vary = b2+b3=0.5,1\n"), std::string::npos);
  EXPECT_NE(first.find("\n# regenerate: by hand\n"), std::string::npos);
  EXPECT_NE(first.find("\npoint,kd,b2+b3,status,failure_reason,"), std::string::npos);
  EXPECT_NE(first.find(",cost,cost_tracking,cost_heading,cost_saturation,cost_chattering,"
                       "cost_constraint,cost_failure,cost_nominal_saturation_excess,gain_kp,"),
            std::string::npos);
  EXPECT_NE(first.find("\n3,4,1,ok,none,"), std::string::npos) << first;
}

TEST(SweepCli, ConfigFileHoldsTheAxes) {
  const auto dir = std::filesystem::temp_directory_path() / "quadtune_sweep_test_config";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const auto config = dir / "sweep.ini";
  std::ofstream(config) << "vary = kd=1,2\nvary = plant=design\nhold = 1\n"
                           "waypoints = 0,0,0,1; 2,0.5,0,1\n";
  const std::string out = (dir / "sweep.csv").string();
  const CommandResult r = quadtune("sweep --config " + config.string() + " --out " + out);
  ASSERT_EQ(r.exit_code, 0) << r.out;
  const std::string csv = read_file(out);
  EXPECT_NE(csv.find("\n1,2,design,"), std::string::npos) << csv;
}

TEST(SweepCli, SweepsAnExtraGainOfTheControllerItFlies) {
  const auto dir = std::filesystem::temp_directory_path() / "quadtune_sweep_test_extra";
  std::filesystem::remove_all(dir);
  const std::string out = (dir / "alpha.csv").string();
  const CommandResult r = quadtune(std::string("sweep ") + kShortFlight +
                                   " --controller super-twisting --vary alpha1=1,2,3 --out " + out);
  ASSERT_EQ(r.exit_code, 0) << r.out;
  const std::string csv = read_file(out);
  EXPECT_NE(csv.find("\npoint,alpha1,status,"), std::string::npos) << csv;
  EXPECT_NE(csv.find(",gain_b4,gain_alpha1,gain_alpha2,"), std::string::npos) << csv;
  EXPECT_NE(csv.find("\n2,3,ok,"), std::string::npos) << csv;
  // Each row is the flight simulate flies with the same gain.
  const CommandResult one = quadtune(std::string("simulate ") + kShortFlight +
                                     " --controller super-twisting --alpha1 3 --json");
  ASSERT_EQ(one.exit_code, 0) << one.out;
  const std::string key = "\"rms_position_error_m\": ";
  const std::size_t at = one.out.find(key);
  ASSERT_NE(at, std::string::npos) << one.out;
  const std::string rms =
      one.out.substr(at + key.size(), one.out.find_first_of(",\n}", at) - at - key.size());
  EXPECT_NE(csv.find("\n2,3,ok,none,0,0,"), std::string::npos) << csv;
  EXPECT_NE(csv.find("," + rms + ","), std::string::npos) << rms << "\n" << csv;
}

TEST(SweepCli, UsageErrorsExitTwo) {
  struct Case {
    std::string args, expect;
  };
  for (const Case& c : std::initializer_list<Case>{
           {"sweep --vary kd=1:2:2", "'out' is required"},
           {"sweep --vary kdd=1:2:2 --out /tmp/x.csv", "did you mean 'kd'"},
           {"sweep --vary kd=0:2:3 --log kd --out /tmp/x.csv", "--log needs lo > 0"},
           {"sweep --vary gains=published --kd 3 --out /tmp/x.csv", "replaces all 14 gains"},
           {"sweep --controller smooth --vary gains=published --eps1 0.2 --out /tmp/x.csv",
            "option 'eps1' with a gains axis: the axis replaces all 14 gains"},
           {"sweep --vary alpha1=1,2 --out /tmp/x.csv",
            "alpha1 is a gain of the super-twisting controller, not of the seed controller; the "
            "seed controller has no gains beyond the 14"},
           {"sweep --controller sigmoid --vary beta4=1 --out /tmp/x.csv",
            "beta4 is a gain of the super-twisting controller, not of the sigmoid controller"},
           {"sweep --vary kd=1 --aggregate median --out /tmp/x.csv", "aggregate"},
           {"sweep --vary kd=1 --threads 0 --out /tmp/x.csv", "threads"},
       }) {
    const CommandResult r = quadtune(c.args);
    EXPECT_EQ(r.exit_code, 2) << c.args << "\n" << r.out;
    EXPECT_NE(r.out.find(c.expect), std::string::npos) << c.args << "\n" << r.out;
  }
}

}  // namespace
}  // namespace quadtune
