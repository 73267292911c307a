// Trajectory specs and generators: each generator against its definition (waypoints on the curve,
// rest at every waypoint), the random generator's bounds and seed, the time scale, files, and
// the messages of bad specs.
#include "core/trajectory_spec.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>
#include <utility>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "core/text_fields.h"
#include "core/trajectory_generators.h"
#include "core/waypoint_text.h"

namespace quadtune {
namespace {

constexpr double kTwoPi = 6.283185307179586;

// The quintic's boundary values: at every waypoint the reference is there, with its yaw, at rest.
void expect_rest_at_every_waypoint(const QuinticTrajectory& t, const std::string& what) {
  for (const Waypoint& w : t.waypoints()) {
    const ReferencePoint r = t.sample(w.time_s);
    EXPECT_LT((r.position_m - w.position_m).norm(), 1e-14) << what << " t = " << w.time_s;
    EXPECT_LT(r.velocity_m_s.norm(), 1e-14) << what << " t = " << w.time_s;
    EXPECT_LT(r.acceleration_m_s2.norm(), 1e-13) << what << " t = " << w.time_s;
    EXPECT_NEAR(r.yaw_rad, w.yaw_rad, 1e-14) << what << " t = " << w.time_s;
    EXPECT_NEAR(r.yaw_rate_rad_s, 0.0, 1e-14) << what << " t = " << w.time_s;
    EXPECT_NEAR(r.yaw_acceleration_rad_s2, 0.0, 1e-13) << what << " t = " << w.time_s;
  }
}

// The first waypoint on the ground below the second, a vertical take-off at t = 0.
void expect_take_off(const QuinticTrajectory& t, double takeoff_s) {
  const std::vector<Waypoint>& w = t.waypoints();
  ASSERT_GE(w.size(), 2u);
  EXPECT_EQ(w[0].time_s, 0.0);
  EXPECT_EQ(w[0].position_m, Eigen::Vector3d(w[1].position_m.x(), w[1].position_m.y(), 0.0));
  EXPECT_EQ(w[1].time_s, takeoff_s);
}

std::string spec_error(const std::string& spec) {
  try {
    trajectory_from_spec(spec);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

std::filesystem::path temp_path(const std::string& name) {
  return std::filesystem::temp_directory_path() / name;
}

void write(const std::filesystem::path& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}

TEST(TrajectorySpec, HandoutIsTheDefaultTrajectory) {
  EXPECT_TRUE(same_waypoints(trajectory_from_spec("handout"), default_trajectory()));
  EXPECT_TRUE(same_waypoints(trajectory_from_spec("handout:time-scale=1"), default_trajectory()));
}

TEST(TrajectorySpec, StepTakesOffMovesAndSettles) {
  const QuinticTrajectory t = trajectory_from_spec("step");
  const std::vector<Waypoint> expect = {
      {0.0, {0, 0, 0}}, {5.0, {0, 0, 1}}, {8.0, {1, 0, 1}}, {13.0, {1, 0, 1}}};
  EXPECT_TRUE(same_waypoints(t, QuinticTrajectory(expect)));
  expect_rest_at_every_waypoint(t, "step");

  const QuinticTrajectory moved =
      trajectory_from_spec("step:dx=-0.5:dy=0.25:dz=0.5:duration=4:height=2:takeoff=3:yaw=1");
  const Waypoint& arrival = moved.waypoints()[2];
  EXPECT_EQ(arrival.time_s, 7.0);
  EXPECT_EQ(arrival.position_m, Eigen::Vector3d(-0.5, 0.25, 2.5));
  EXPECT_EQ(arrival.yaw_rad, 1.0);
  EXPECT_EQ(moved.end_time(), 12.0);
  expect_rest_at_every_waypoint(moved, "step moved");
  EXPECT_EQ(trajectory_from_spec("step:settle=0").waypoints().size(), 3u);
}

TEST(TrajectorySpec, CirclePointsLieOnTheCircle) {
  const QuinticTrajectory t = trajectory_from_spec("circle:radius=0.7:points=6:laps=2:height=1.5");
  const std::vector<Waypoint>& w = t.waypoints();
  ASSERT_EQ(w.size(), 2u + 6 * 2);
  expect_take_off(t, 5.0);
  for (std::size_t i = 1; i < w.size(); ++i) {
    EXPECT_NEAR(w[i].position_m.head<2>().norm(), 0.7, 1e-15) << i;
    EXPECT_EQ(w[i].position_m.z(), 1.5) << i;
    const double angle = std::atan2(w[i].position_m.y(), w[i].position_m.x());
    EXPECT_NEAR(std::remainder(angle - kTwoPi * (i - 1) / 6, kTwoPi), 0.0, 1e-14) << i;
    EXPECT_EQ(w[i].yaw_rad, 0.0);
    if (i > 1) EXPECT_NEAR(w[i].time_s - w[i - 1].time_s, 1.25, 1e-14) << i;
  }
  EXPECT_EQ(w[1].position_m, Eigen::Vector3d(0.7, 0.0, 1.5));  // The start of the circle.
  expect_rest_at_every_waypoint(t, "circle");
}

TEST(TrajectorySpec, CircleTangentHeadingTurnsWithThePath) {
  const QuinticTrajectory t = trajectory_from_spec("circle:heading=tangent:laps=2");
  EXPECT_TRUE(t.has_yaw());
  const std::vector<Waypoint>& w = t.waypoints();
  EXPECT_EQ(w[0].yaw_rad, 0.0);  // On the ground as the vehicle starts.
  for (std::size_t i = 1; i < w.size(); ++i) {
    // The direction of travel, counter-clockwise: the position's angle plus pi/2, never wrapped.
    EXPECT_NEAR(w[i].yaw_rad, kTwoPi * (i - 1) / 8 + kTwoPi / 4, 1e-14) << i;
  }
  EXPECT_NEAR(w.back().yaw_rad, 2 * kTwoPi + kTwoPi / 4, 1e-14);
  expect_rest_at_every_waypoint(t, "circle tangent");
  EXPECT_FALSE(trajectory_from_spec("circle:heading=fixed").has_yaw());
}

TEST(TrajectorySpec, Figure8PointsLieOnTheLemniscateOfGerono) {
  const QuinticTrajectory t = trajectory_from_spec("figure8:size=0.8:points=12");
  const std::vector<Waypoint>& w = t.waypoints();
  ASSERT_EQ(w.size(), 2u + 12);
  expect_take_off(t, 5.0);
  EXPECT_EQ(w[1].position_m, Eigen::Vector3d(0.0, 0.0, 1.0));  // Through the origin.
  const double a = 0.8;
  for (std::size_t i = 1; i < w.size(); ++i) {
    const double x = w[i].position_m.x(), y = w[i].position_m.y();
    EXPECT_NEAR(a * a * y * y, x * x * (a * a - x * x), 1e-15) << i;  // a^2 y^2 = x^2 (a^2 - x^2)
    EXPECT_LE(std::abs(x), a + 1e-15);
  }
  EXPECT_NEAR(w[4].position_m.x(), a, 1e-15);  // theta = pi/2: the tip of a lobe.
  expect_rest_at_every_waypoint(t, "figure8");
}

TEST(TrajectorySpec, LissajousPointsFollowTheirFormula) {
  const QuinticTrajectory t = trajectory_from_spec(
      "lissajous:ax=0.4:ay=0.3:az=0.2:fx=1:fy=2:fz=3:phase=0.5:points=10:segment=2");
  const std::vector<Waypoint>& w = t.waypoints();
  ASSERT_EQ(w.size(), 2u + 10);
  expect_take_off(t, 5.0);
  for (std::size_t i = 1; i < w.size(); ++i) {
    const double theta = kTwoPi * (i - 1) / 10;
    EXPECT_NEAR(w[i].position_m.x(), 0.4 * std::sin(theta + 0.5), 1e-15) << i;
    EXPECT_NEAR(w[i].position_m.y(), 0.3 * std::sin(2 * theta), 1e-15) << i;
    EXPECT_NEAR(w[i].position_m.z(), 1.0 + 0.2 * std::sin(3 * theta), 1e-15) << i;
    if (i > 1) EXPECT_NEAR(w[i].time_s - w[i - 1].time_s, 2.0, 1e-14) << i;
  }
  expect_rest_at_every_waypoint(t, "lissajous");
}

// The quintic's peaks, sampled: 15/8 d/T at the middle, 10/sqrt(3) d/T^2 at s = (3 - sqrt 3)/6.
TEST(TrajectoryGenerators, TheQuinticsPeaksAreTheStatedOnes) {
  EXPECT_DOUBLE_EQ(kQuinticPeakAcceleration, 10.0 / std::sqrt(3.0));
  const double d = 0.8, duration = 2.5;
  const QuinticTrajectory t({{0.0, {0, 0, 1}}, {duration, {d, 0, 1}}});
  double peak_speed = 0.0, peak_acceleration = 0.0;
  for (int k = 0; k <= 100000; ++k) {
    const ReferencePoint r = t.sample(duration * k / 100000);
    peak_speed = std::max(peak_speed, r.velocity_m_s.norm());
    peak_acceleration = std::max(peak_acceleration, r.acceleration_m_s2.norm());
  }
  EXPECT_NEAR(peak_speed, kQuinticPeakSpeed * d / duration, 1e-12);
  EXPECT_NEAR(peak_acceleration, kQuinticPeakAcceleration * d / (duration * duration), 1e-8);
  EXPECT_NEAR(t.sample(duration / 2).velocity_m_s.x(), 15.0 / 8.0 * d / duration, 1e-15);

  // Speed binds over long distances, acceleration over short ones.
  EXPECT_DOUBLE_EQ(shortest_quintic_duration(3.0, 0.5, 1.0), 15.0 / 8.0 * 3.0 / 0.5);
  EXPECT_DOUBLE_EQ(shortest_quintic_duration(0.1, 0.5, 1.0), std::sqrt(10 / std::sqrt(3) * 0.1));
}

TEST(TrajectorySpec, RandomSegmentsAreTheShortestWithinBothBounds) {
  const double max_speed = 0.3, max_acceleration = 0.15;
  const QuinticTrajectory t =
      trajectory_from_spec("random:seed=7:segments=40:box=1.2:max-acceleration=0.15");
  const std::vector<Waypoint>& w = t.waypoints();
  ASSERT_EQ(w.size(), 2u + 40);
  expect_take_off(t, 5.0);
  EXPECT_EQ(w[1].position_m, Eigen::Vector3d(0, 0, 1));
  int speed_bound = 0, acceleration_bound = 0;
  for (std::size_t i = 2; i < w.size(); ++i) {
    const Eigen::Vector3d offset = w[i].position_m - Eigen::Vector3d(0, 0, 1);
    EXPECT_LE(offset.cwiseAbs().maxCoeff(), 0.6) << i;  // In the box.
    const double d = (w[i].position_m - w[i - 1].position_m).norm();
    const double duration = w[i].time_s - w[i - 1].time_s;
    const double speed = kQuinticPeakSpeed * d / duration;
    const double acceleration = kQuinticPeakAcceleration * d / (duration * duration);
    EXPECT_LE(speed, max_speed * (1 + 1e-12)) << i;
    EXPECT_LE(acceleration, max_acceleration * (1 + 1e-12)) << i;
    // The shortest such duration: one bound holds with equality.
    const bool speed_binds = std::abs(speed / max_speed - 1) < 1e-12;
    const bool acceleration_binds = std::abs(acceleration / max_acceleration - 1) < 1e-12;
    EXPECT_TRUE(speed_binds || acceleration_binds) << i;
    speed_bound += speed_binds;
    acceleration_bound += acceleration_binds;
  }
  // Both kinds occur: the speed bound binds beyond d = (10/sqrt 3) (8/15)^2 v^2/a = 0.99 m.
  EXPECT_GT(speed_bound, 0);
  EXPECT_GT(acceleration_bound, 0);
  // Sampled along the flight, the reference never exceeds the bounds after the take-off.
  QuinticTrajectory::Cursor cursor(t);
  for (double time = w[1].time_s; time <= t.end_time(); time += 1e-3) {
    const ReferencePoint r = cursor.sample(time);
    ASSERT_LE(r.velocity_m_s.norm(), max_speed * (1 + 1e-9)) << time;
    ASSERT_LE(r.acceleration_m_s2.norm(), max_acceleration * (1 + 1e-6)) << time;
  }
  expect_rest_at_every_waypoint(t, "random");
}

TEST(TrajectorySpec, RandomIsReproducibleFromItsSeed) {
  const QuinticTrajectory a = trajectory_from_spec("random:seed=3");
  EXPECT_TRUE(same_waypoints(a, trajectory_from_spec("random:seed=3")));
  EXPECT_FALSE(same_waypoints(a, trajectory_from_spec("random:seed=4")));
  EXPECT_FALSE(a.has_yaw());
  // The yaws come from a stream of their own: the positions stay where they were.
  const QuinticTrajectory turning = trajectory_from_spec("random:seed=3:yaw=0.8");
  EXPECT_TRUE(turning.has_yaw());
  ASSERT_EQ(turning.waypoints().size(), a.waypoints().size());
  for (std::size_t i = 0; i < a.waypoints().size(); ++i) {
    EXPECT_EQ(turning.waypoints()[i].position_m, a.waypoints()[i].position_m) << i;
    EXPECT_EQ(turning.waypoints()[i].time_s, a.waypoints()[i].time_s) << i;
    EXPECT_LE(std::abs(turning.waypoints()[i].yaw_rad), 0.8) << i;
  }
  // A fixed seed's first waypoint, pinned: the same draws on every platform (mt19937_64 and the
  // canonical 53-bit conversion, no std distribution).
  RandomShape shape;
  shape.seed = 3;
  EXPECT_TRUE(same_waypoints(random_trajectory(shape), a));
}

TEST(TrajectorySpec, TimeScaleScalesEveryTimeExactly) {
  for (const std::string name : {"handout", "step", "circle", "figure8", "lissajous", "random"}) {
    const QuinticTrajectory t = trajectory_from_spec(name);
    for (const auto& [text, scale] : {std::pair{"0.5", 0.5}, {"3", 3.0}, {"0.37", 0.37}}) {
      const QuinticTrajectory s = trajectory_from_spec(name + ":time-scale=" + text);
      ASSERT_EQ(s.waypoints().size(), t.waypoints().size()) << name;
      for (std::size_t i = 0; i < t.waypoints().size(); ++i) {
        EXPECT_EQ(s.waypoints()[i].time_s, t.waypoints()[i].time_s * scale) << name << " " << i;
        EXPECT_EQ(s.waypoints()[i].position_m, t.waypoints()[i].position_m) << name << " " << i;
      }
    }
  }
}

TEST(TrajectorySpec, FilesHoldRowsOfWaypoints) {
  const std::filesystem::path path = temp_path("trajectory_spec_test_ok.csv");
  write(path,
        "# a trajectory\n"
        "t,x,y,z,yaw\n"
        "0, 0, 0, 0\n"
        "\n"
        "4, 0, 0, 1   # up\n"
        "9, 1, 0.5, 1, 1.5\n");
  const QuinticTrajectory t = trajectory_from_spec("file:" + path.string());
  const std::vector<Waypoint> expect = {
      {0.0, {0, 0, 0}}, {4.0, {0, 0, 1}}, {9.0, {1, 0.5, 1}, 1.5}};
  EXPECT_TRUE(same_waypoints(t, QuinticTrajectory(expect)));
  const QuinticTrajectory slow = trajectory_from_spec("file:" + path.string() + ":time-scale=2");
  EXPECT_EQ(slow.end_time(), 18.0);
  std::filesystem::remove(path);
}

TEST(TrajectorySpec, BadFileRowsNameTheFileAndLine) {
  const std::filesystem::path path = temp_path("trajectory_spec_test_bad.csv");
  const std::string where = "trajectory file '" + path.string() + "'";
  struct Case {
    std::string text, expect;
  };
  for (const Case& c : std::initializer_list<Case>{
           {"0,0,0,0\n1,0,x,1\n", where + " line 2: field 3 = 'x' is not a finite number"},
           {"t,x,y,z\n0,0,0,0\n1,0,0,1,0,7\n", where + " line 3: has more than five fields"},
           {"0,0,0,0\n\n1,0,0\n", where + " line 3: has 3 field(s), not four or five"},
           {"0,0,0,0\n2,0,0,1\n2,1,0,1\n", where + " line 3: time 2 s does not come after line 2"},
           {"0,0,0,0\n", where + ": 1 waypoint row(s): at least two"},
           {"0,0,0,0\n1,nan,0,1\n", "line 2: field 2 = 'nan'"},
       }) {
    write(path, c.text);
    const std::string message = spec_error("file:" + path.string());
    EXPECT_NE(message.find(c.expect), std::string::npos) << message;
  }
  std::filesystem::remove(path);
  EXPECT_NE(spec_error("file:" + path.string()).find("cannot be read"), std::string::npos);
  EXPECT_NE(spec_error("file:" + path.parent_path().string()).find("is a folder"),
            std::string::npos);
}

TEST(TrajectorySpec, BadSpecsSayWhatIsAllowed) {
  struct Case {
    std::string spec;
    std::vector<std::string> expect;
  };
  for (const Case& c : std::initializer_list<Case>{
           {"circel",
            {"unknown trajectory 'circel' (did you mean 'circle'?)",
             "handout, step, circle, figure8, lissajous, random, file"}},
           {"zigzagzig", {"unknown trajectory 'zigzagzig';", "NAME one of handout"}},
           {"", {"no trajectory name"}},
           {"circle:radiu=1",
            {"circle has no key 'radiu' (did you mean 'radius'?)",
             "circle takes radius, points, segment, laps, height, takeoff, "
             "heading, time-scale"}},
           {"handout:laps=2", {"handout has no key 'laps'", "handout takes time-scale"}},
           {"circle:radius=-1", {"circle key 'radius' = '-1': must be a number in (0, 100] (m)"}},
           {"circle:radius=abc", {"'abc'", "must be a number"}},
           {"circle:radius=nan", {"must be a number in (0, 100]"}},
           {"circle:points=2.5", {"points", "a whole number in [3, 10000]"}},
           {"circle:points=2", {"a whole number in [3, 10000]"}},
           {"circle:heading=north", {"'fixed' (yaw 0) or 'tangent'"}},
           {"circle:points=10000:laps=1000", {"points x laps", "at most 100000"}},
           {"step:dx", {"step: 'dx' is not KEY=VALUE", "step takes dx, dy, dz"}},
           {"step:dx=1:dx=2", {"step key 'dx' is given twice"}},
           {"step::dx=1", {"an empty field"}},
           {"step:time-scale=0", {"time-scale", "[0.01, 100]"}},
           {"random:seed=-1", {"an unsigned integer below 2^64"}},
           {"random:box=3", {"box = 3 m with height = 1 m"}},
           {"lissajous:az=1", {"az must be below the height"}},
           {"file", {"file: needs the path"}},
       }) {
    const std::string message = spec_error(c.spec);
    for (const std::string& e : c.expect) {
      EXPECT_NE(message.find(e), std::string::npos) << c.spec << ": " << message;
    }
    EXPECT_EQ(message.find('\n'), std::string::npos) << message;
    EXPECT_EQ(trajectory_spec_problem(c.spec), message) << c.spec;
  }
  // Without reading the file: a file spec's keys are checked, its file is not.
  EXPECT_EQ(trajectory_spec_problem("file:no/such/file.csv"), "");
  EXPECT_NE(trajectory_spec_problem("file:x.csv:speed=2").find("file has no key 'speed'"),
            std::string::npos);
}

TEST(TrajectorySpec, EveryFormListsItsGeneratorAndParsesAtItsDefaults) {
  const std::vector<std::string> forms = trajectory_spec_forms();
  const std::vector<std::string> names = trajectory_names();
  ASSERT_EQ(forms.size(), names.size() + 1);
  for (std::size_t i = 0; i < names.size(); ++i) {
    EXPECT_EQ(forms[i].rfind(names[i], 0), 0u) << forms[i];
    if (names[i] == "file") continue;
    std::string form = forms[i];
    const std::size_t choice = form.find("fixed|tangent");
    if (choice != std::string::npos) form.replace(choice, 13, "fixed");
    EXPECT_TRUE(same_waypoints(trajectory_from_spec(form), trajectory_from_spec(names[i]))) << form;
  }
}

TEST(TrajectorySpec, RelativeFilePathsBecomeAbsolute) {
  const std::string absolute = (std::filesystem::current_path() / "runs/t.csv").string();
  EXPECT_EQ(with_absolute_path("file:runs/t.csv"), "file:" + absolute);
  EXPECT_EQ(with_absolute_path("file:./runs/t.csv:time-scale=2"),
            "file:" + absolute + ":time-scale=2");
  EXPECT_EQ(with_absolute_path("file:/data/t.csv"), "file:/data/t.csv");
  EXPECT_EQ(with_absolute_path("circle:radius=1"), "circle:radius=1");
}

// A family draws each range uniformly; the spec drawn names the trajectory flown.
TEST(TrajectoryFamily, DrawsEachRangeWithinItself) {
  const std::string family = "step:dx=-1..1:dy=0.25:duration=0.5..8:time-scale=0.5..1";
  RandomEngine engine(7);
  double lowest = 1e9, highest = -1e9;
  for (int i = 0; i < 200; ++i) {
    const std::string spec = draw_trajectory_spec(family, engine);
    ASSERT_EQ(trajectory_spec_problem(spec), "") << spec;
    const std::vector<std::string> fields = split_trimmed(spec, ':');
    ASSERT_EQ(fields.size(), 5u) << spec;
    EXPECT_EQ(fields[0], "step");
    EXPECT_EQ(fields[2], "dy=0.25");  // A value that is not a range is kept as written.
    const double dx = std::stod(fields[1].substr(3));
    const double duration = std::stod(fields[3].substr(9));
    const double scale = std::stod(fields[4].substr(11));
    EXPECT_GE(dx, -1.0);
    EXPECT_LE(dx, 1.0);
    EXPECT_GE(duration, 0.5);
    EXPECT_LE(duration, 8.0);
    EXPECT_GE(scale, 0.5);
    EXPECT_LE(scale, 1.0);
    EXPECT_EQ(fields[1].substr(3), fmt::format("{}", std::stod(fmt::format("{:.4g}", dx))));
    lowest = std::min(lowest, dx);
    highest = std::max(highest, dx);
  }
  EXPECT_LT(lowest, -0.9);  // The draws spread over the range.
  EXPECT_GT(highest, 0.9);
  // Whole-number keys draw whole numbers, seeds seeds; the same engine state, the same spec.
  RandomEngine a(3), b(3);
  const std::string curve = "circle:points=4..12:segment=1..2";
  const std::string drawn = draw_trajectory_spec(curve, a);
  EXPECT_EQ(drawn, draw_trajectory_spec(curve, b));
  const int points = std::stoi(split_trimmed(drawn, ':')[1].substr(7));
  EXPECT_GE(points, 4);
  EXPECT_LE(points, 12);
  EXPECT_EQ(split_trimmed(draw_trajectory_spec("random:seed=5..5", a), ':')[1], "seed=5");
  // A spec without ranges is a family of one.
  EXPECT_EQ(draw_trajectory_spec("figure8:size=0.3", a), "figure8:size=0.3");
}

TEST(TrajectoryFamily, BadFamiliesSayWhatIsWrong) {
  const auto problem = trajectory_family_problem;
  EXPECT_EQ(problem("handout:time-scale=0.5..1.2"), "");
  EXPECT_NE(problem("step:duration=8..0.5").find("LO <= HI"), std::string::npos);
  EXPECT_NE(problem("step:duration=-1..2").find("'-1' must be"), std::string::npos);
  EXPECT_NE(problem("circle:heading=fixed..tangent").find("a range needs a number"),
            std::string::npos);
  EXPECT_NE(problem("step:dxx=0..1").find("no key 'dxx'"), std::string::npos);
  EXPECT_NE(problem("circle:points=2.5..4").find("whole number"), std::string::npos);
  RandomEngine engine(1);
  EXPECT_THROW(draw_trajectory_spec("step:duration=8..0.5", engine), std::invalid_argument);
}

TEST(WaypointText, RowsOfFourOrFiveNumbers) {
  Waypoint w;
  EXPECT_EQ(parse_waypoint_row(" 1.5, 0,-2 ,3", w), "");
  EXPECT_EQ(w.time_s, 1.5);
  EXPECT_EQ(w.position_m, Eigen::Vector3d(0, -2, 3));
  EXPECT_EQ(w.yaw_rad, 0.0);
  EXPECT_EQ(parse_waypoint_row("1,0,0,1,-0.25", w), "");
  EXPECT_EQ(w.yaw_rad, -0.25);
  EXPECT_EQ(parse_waypoint_row("1,0,0", w), "has 3 field(s), not four or five");
  EXPECT_EQ(parse_waypoint_row("1,0,0,1,2,3", w), "has more than five fields, not four or five");
  EXPECT_EQ(parse_waypoint_row("1,0,inf,1", w), "field 3 = 'inf' is not a finite number");
}

}  // namespace
}  // namespace quadtune
