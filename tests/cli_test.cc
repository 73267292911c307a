// The quadtune binary end to end: options, config and gains files, JSON output, exit codes.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "tests/run_quadtune.h"

namespace {

using quadtune::testing::CommandResult;

CommandResult quadtune(const std::string& args) { return quadtune::testing::run_quadtune(args); }

std::string temp_file(const std::string& name, const std::string& contents) {
  const auto path = std::filesystem::temp_directory_path() / ("quadtune_cli_test_" + name);
  std::ofstream(path) << contents;
  return path.string();
}

TEST(Cli, TopLevelHelpNamesEveryOptbenchFunction) {
  const CommandResult r = quadtune("--help");
  ASSERT_EQ(r.exit_code, 0) << r.out;
  for (const char* f : {"sphere", "ellipsoid", "rosenbrock", "rastrigin"}) {
    EXPECT_NE(r.out.find(f), std::string::npos) << f << "\n" << r.out;
  }
}

TEST(Cli, HelpShowsDefaultsInTheirShortestForm) {
  for (const char* command : {"tune", "simulate", "sweep", "optbench", "bench"}) {
    const CommandResult r = quadtune(std::string(command) + " --help");
    ASSERT_EQ(r.exit_code, 0) << r.out;
    // Boost's own text of 0.15 is 0.14999999999999999: no default needs 12 digits.
    for (std::size_t at = r.out.find("(="); at != std::string::npos;
         at = r.out.find("(=", at + 1)) {
      const std::string shown = r.out.substr(at, r.out.find(')', at) - at + 1);
      EXPECT_LT(shown.size(), 14u) << command << ": " << shown;
    }
  }
  const std::string tune = quadtune("tune --help").out;
  EXPECT_NE(tune.find("--initial-step arg (=0.15)"), std::string::npos) << tune;
  EXPECT_NE(tune.find("--heading-scale arg (=0.05)"), std::string::npos) << tune;
}

TEST(Cli, BenchTimesEveryControllerAgainstTheSeedsLawInTheSameRun) {
  const CommandResult json = quadtune("bench --controllers-only --repetitions 1 --json");
  ASSERT_EQ(json.exit_code, 0) << json.out;
  // The seed's law against itself, in the same repetition, is exactly 1.
  EXPECT_NE(json.out.find("\"controllers\": {\"seed\":{\"rollout_ms_crazys\":"), std::string::npos)
      << json.out;
  EXPECT_NE(json.out.find("\"over_seed_crazys\":1,\"over_seed_design\":1}"), std::string::npos)
      << json.out;
  for (const char* law : {"sigmoid", "super-twisting", "smooth"}) {
    EXPECT_NE(json.out.find(std::string("\"") + law + "\":{\"rollout_ms_crazys\":"),
              std::string::npos)
        << law << "\n"
        << json.out;
  }
  const CommandResult table = quadtune("bench --controllers-only --repetitions 1");
  ASSERT_EQ(table.exit_code, 0) << table.out;
  EXPECT_NE(table.out.find("  super-twisting  crazys "), std::string::npos) << table.out;
  EXPECT_NE(table.out.find("(1.000x)   design "), std::string::npos) << table.out;
}

TEST(Cli, SimulateJsonHasTheDocumentedKeys) {
  const CommandResult r = quadtune("simulate --plant design --kd 5 --json");
  ASSERT_EQ(r.exit_code, 0) << r.out;
  for (const char* key : {"status", "rms_position_error_m", "max_position_error_m", "rms_error_x_m",
                          "rms_error_y_m", "rms_error_z_m", "saturation_fraction",
                          "peak_rotor_speed_rad_s", "final_rotor_speed_rad_s", "chattering"}) {
    EXPECT_NE(r.out.find(std::string("\"") + key + "\":"), std::string::npos) << key;
  }
  EXPECT_NE(r.out.find("\"status\": \"ok\""), std::string::npos) << r.out;
}

TEST(Cli, SimulateShowsTheFourteenGainsItFlew) {
  const std::string gains =
      "kp 40, kd 5, k1 15, k2 100, k3 100, k4 10, lambda1 7, lambda2 15, "
      "lambda3 15, lambda4 5, b1 1, b2 1, b3 0.25, b4 1";
  const std::string options = "simulate --plant design --hold 0 --kd 5 --b3 0.25";
  const CommandResult table = quadtune(options);
  ASSERT_EQ(table.exit_code, 0) << table.out;
  EXPECT_NE(table.out.find("gains flown       " + gains + "\n"), std::string::npos) << table.out;
  const CommandResult json = quadtune(options + " --json");
  ASSERT_EQ(json.exit_code, 0) << json.out;
  EXPECT_NE(json.out.find("\"gains\": {\"kp\":40,\"kd\":5,\"k1\":15,\"k2\":100,\"k3\":100,"
                          "\"k4\":10,\"lambda1\":7,\"lambda2\":15,\"lambda3\":15,\"lambda4\":5,"
                          "\"b1\":1,\"b2\":1,\"b3\":0.25,\"b4\":1}"),
            std::string::npos)
      << json.out;
  EXPECT_NE(json.out.find("\"gains_source\": \"published + options\""), std::string::npos)
      << json.out;
  const std::string trace = temp_file("gains_trace.csv", "");  // Exists: replaced when asked.
  ASSERT_EQ(quadtune(options + " --trace " + trace + " --overwrite").exit_code, 0);
  std::ifstream in(trace);
  std::string header;
  for (std::string line; std::getline(in, line) && line.rfind("#", 0) == 0;) header += line + "\n";
  EXPECT_NE(header.find("# gains flown " + gains + "\n"), std::string::npos) << header;
}

TEST(Cli, PublishedSetDivergesOnDesignWithAStatusNotAnError) {
  const CommandResult r = quadtune("simulate --plant design --gains published --json");
  EXPECT_EQ(r.exit_code, 0) << r.out;
  EXPECT_NE(r.out.find("\"status\": \"diverged\""), std::string::npos) << r.out;
}

TEST(Cli, ConfigFileTakesTheCommandLineKeys) {
  const std::string config = temp_file("flight.ini", "# a flight\nplant = design\nkd = 5\n");
  const CommandResult from_file = quadtune("simulate --json --config " + config);
  const CommandResult from_options = quadtune("simulate --json --plant design --kd 5");
  ASSERT_EQ(from_file.exit_code, 0) << from_file.out;
  EXPECT_EQ(from_file.out.substr(from_file.out.find("\"rms")),
            from_options.out.substr(from_options.out.find("\"rms")));
  // The command line wins over the file.
  const CommandResult overridden = quadtune("simulate --json --config " + config + " --kd 1");
  EXPECT_NE(overridden.out.find("\"status\": \"diverged\""), std::string::npos) << overridden.out;
}

TEST(Cli, SeveralConfigFilesEachAddTheirKeys) {
  const std::string plant = temp_file("plant.ini", "plant = design\n");
  const std::string gain = temp_file("gain.ini", "kd = 5\n");
  const CommandResult from_files =
      quadtune("simulate --json --config " + plant + " --config " + gain);
  const CommandResult from_options = quadtune("simulate --json --plant design --kd 5");
  ASSERT_EQ(from_files.exit_code, 0) << from_files.out;
  EXPECT_EQ(from_files.out.substr(from_files.out.find("\"rms")),
            from_options.out.substr(from_options.out.find("\"rms")));
}

// A 3 s flight on the design plant, one training plant and three searched gains: a tune in a
// fraction of a second.
std::string short_tune(const std::string& options, const std::string& out) {
  const std::string dir = (std::filesystem::temp_directory_path() / out).string();
  std::filesystem::remove_all(dir);
  return "tune --plant design --hold 2 --waypoints '0,0,0,0; 1,0,0,0.3' --free kp,kd,k1 "
         "--scenarios 1 --validation-plants 2 " +
         options + " --out " + dir;
}

std::string read_text(const std::string& path) {
  std::ifstream in(path);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

TEST(Cli, TuneReportsWhatThePolishDidInTheSummaryAndOnStdout) {
  const CommandResult r =
      quadtune(short_tune("--budget 100 --polish --polish-share 0.5", "quadtune_cli_polish"));
  ASSERT_EQ(r.exit_code, 0) << r.out;
  EXPECT_NE(r.out.find("polish: Ceres Levenberg-Marquardt, "), std::string::npos) << r.out;
  const std::string summary =
      read_text((std::filesystem::temp_directory_path() / "quadtune_cli_polish/summary.json"));
  for (const char* key : {"\"polish\": {\"ran\":true,", "\"iterations\":", "\"accepted_steps\":",
                          "\"termination\":\"", "\"message\":\"",
                          "\"cost_before\":", "\"cost_after\":", "\"ceres_initial_cost\":"}) {
    EXPECT_NE(summary.find(key), std::string::npos) << key << "\n" << summary;
  }
  EXPECT_EQ(summary.find("\"polished\""), std::string::npos) << summary;
  EXPECT_EQ(summary.find("\"termination\":\"FAILURE\""), std::string::npos) << summary;

  const CommandResult skipped =
      quadtune(short_tune("--budget 100 --polish --polish-share 0.1", "quadtune_cli_no_polish"));
  ASSERT_EQ(skipped.exit_code, 0) << skipped.out;
  EXPECT_NE(skipped.out.find("polish: skipped, the polish budget of 10 rollouts is less than a "
                             "Jacobian and one step (14 rollouts)"),
            std::string::npos)
      << skipped.out;
  const std::string none =
      read_text((std::filesystem::temp_directory_path() / "quadtune_cli_no_polish/summary.json"));
  EXPECT_NE(none.find("\"polish\": {\"ran\":false,\"improved\":false,\"iterations\":0"),
            std::string::npos)
      << none;
  EXPECT_NE(none.find("\"termination\":\"SKIPPED\""), std::string::npos) << none;
}

TEST(Cli, TuneSaysWhyTheSearchStoppedAndNamesEveryFileItWrote) {
  // BOBYQA converges on three gains long before 2000 rollouts.
  const CommandResult r =
      quadtune(short_tune("--algo bobyqa --budget 2000", "quadtune_cli_stop_reason"));
  ASSERT_EQ(r.exit_code, 0) << r.out;
  EXPECT_NE(r.out.find("search stopped: converged ("), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("ROUNDOFF_LIMITED"), std::string::npos)
      << r.out;  // NLopt's words, not ours.
  const auto at = r.out.find("search stopped:");
  ASSERT_NE(at, std::string::npos);
  const std::string line = r.out.substr(at, r.out.find('\n', at) - at);
  EXPECT_NE(line.find(" of 2000 rollouts"), std::string::npos) << line;
  EXPECT_EQ(line.find("after 2000 of"), std::string::npos) << line;
  const std::string wrote = r.out.substr(r.out.find("wrote "));
  for (const char* file :
       {"history.csv", "best_gains.ini", "summary.json", "config.ini", "scenario.ini"}) {
    EXPECT_NE(wrote.find(std::string("quadtune_cli_stop_reason/") + file), std::string::npos)
        << file << "\n"
        << wrote;
  }
}

TEST(Cli, GainsFileRoundTrip) {
  const std::string gains =
      temp_file("gains.ini",
                "kp = 40\nkd = 5\nk1 = 15\nk2 = 100\nk3 = 100\nk4 = 10\nlambda1 = 7\nlambda2 = 15\n"
                "lambda3 = 15\nlambda4 = 5\nb1 = 1\nb2 = 1\nb3 = 1\nb4 = 1\n");
  const CommandResult from_file = quadtune("simulate --plant design --json --gains " + gains);
  const CommandResult from_options = quadtune("simulate --plant design --json --kd 5");
  ASSERT_EQ(from_file.exit_code, 0) << from_file.out;
  EXPECT_EQ(from_file.out.substr(from_file.out.find("\"flight")),
            from_options.out.substr(from_options.out.find("\"flight")));
}

TEST(Cli, UsageErrorsExitTwoAndNameTheOption) {
  struct Case {
    std::string args, expect;
  };
  const std::string partial = temp_file("partial.ini", "kp = 40\n");
  const std::string unknown_key = temp_file("unknown.ini", "kdd = 5\n");
  for (const Case& c : std::initializer_list<Case>{
           {"simulate --plant gazebo", "'plant' = 'gazebo'"},
           {"simulate --kd -1", "option 'kd' = '-1'"},
           {"simulate --b2 0", "option 'b2' = '0'"},
           {"simulate --kd five", "kd"},
           {"simulate --lamda1 3", "did you mean 'lambda1'"},
           {"simulate --plant-step 0.002", "plant-step"},
           {"simulate --seed -3", "seed"},
           {"simulate --gains /nonexistent/gains.ini", "/nonexistent/gains.ini"},
           {"simulate --gains " + partial, "lacks kd"},
           {"simulate --config " + unknown_key, "did you mean 'kd'"},
           {"simulate --waypoints '0,0,0,0; 5,0,0,1; 4,1,0,1'", "waypoint 2"},
           {"fly", "unknown command"},
       }) {
    const CommandResult r = quadtune(c.args);
    EXPECT_EQ(r.exit_code, 2) << c.args << "\n" << r.out;
    EXPECT_NE(r.out.find(c.expect), std::string::npos) << c.args << "\n" << r.out;
  }
}

TEST(Cli, TraceIsWrittenWithItsHeader) {
  const auto path = std::filesystem::temp_directory_path() / "quadtune_cli_test_trace.csv";
  std::filesystem::remove(path);
  const CommandResult r = quadtune(
      "simulate --plant design --kd 5 --hold 0 --waypoints '0,0,0,1; 1,0.1,0,1' "
      "--trace " +
      path.string());
  ASSERT_EQ(r.exit_code, 0) << r.out;
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line.rfind("# quadtune trace: quadtune simulate", 0), 0u) << line;
  int rows = 0;
  while (std::getline(in, line)) rows += line[0] != '#';
  EXPECT_EQ(rows, 1 + 1000);  // Header row and one row a control step for 1 s at 1 kHz.
}

// The header names the command, but not the file it went to, so two runs into two files give
// the same bytes (and a trace does not change with where it is kept).
TEST(Cli, TracesOfTheSameFlightInTwoFilesAreByteIdentical) {
  const auto dir = std::filesystem::temp_directory_path();
  const auto first = dir / "quadtune_cli_test_trace_a.csv",
             second = dir / "quadtune_cli_test_b.csv";
  const std::string flight = "simulate --hold 0 --waypoints '0,0,0,1; 1,0.1,0,1' --noise-rate 0.01";
  std::filesystem::remove(first);  // A trace is not written over an earlier run's.
  std::filesystem::remove(second);
  ASSERT_EQ(quadtune(flight + " --trace " + first.string()).exit_code, 0);
  ASSERT_EQ(quadtune(flight + " --trace=" + second.string()).exit_code, 0);
  const std::string a = quadtune::testing::read_file_bytes(first);
  EXPECT_GT(a.size(), 1000u);
  EXPECT_EQ(a, quadtune::testing::read_file_bytes(second));
  EXPECT_EQ(a.find("quadtune_cli_test"), std::string::npos);
  EXPECT_NE(a.find("--noise-rate 0.01"), std::string::npos);
}

// --- Trajectories -----------------------------------------------------------------------

// The part of simulate's JSON from the flight's duration on (the gains source and plant before it
// say where the options came from).
std::string flight_part(const CommandResult& r) { return r.out.substr(r.out.find("\"flight")); }

TEST(Cli, TrajectorySpecsFlyAndTimeScaleAppliesToAnyTrajectory) {
  const std::string design = "simulate --plant design --kd 5 --hold 0.5 --json";
  const CommandResult circle = quadtune(design + " --trajectory circle:segment=1.25:laps=1");
  ASSERT_EQ(circle.exit_code, 0) << circle.out;
  EXPECT_NE(circle.out.find("\"status\": \"ok\""), std::string::npos) << circle.out;
  EXPECT_NE(circle.out.find("\"flight_duration_s\": 15.5"), std::string::npos) << circle.out;
  // --time-scale on a spec, on waypoints, and as the spec's own key.
  const CommandResult scaled = quadtune(design + " --trajectory circle --time-scale 2");
  EXPECT_NE(scaled.out.find("\"flight_duration_s\": 30.5"), std::string::npos) << scaled.out;
  EXPECT_EQ(flight_part(scaled),
            flight_part(quadtune(design + " --trajectory circle:time-scale=2")));
  const CommandResult waypoints =
      quadtune(design + " --waypoints '0,0,0,0; 2,0,0,1' --time-scale 0.5");
  EXPECT_NE(waypoints.out.find("\"flight_duration_s\": 1.5"), std::string::npos) << waypoints.out;
  // The handout spec is the default flight.
  EXPECT_EQ(flight_part(quadtune(design + " --trajectory handout")), flight_part(quadtune(design)));
}

TEST(Cli, WaypointsTakeAYawAsTheirFifthValue) {
  const std::string design = "simulate --plant design --kd 5 --hold 0.5 --json --waypoints ";
  const CommandResult flat = quadtune(design + "'0,0,0,0; 3,0,0,1; 6,0.5,0,1'");
  const CommandResult turning = quadtune(design + "'0,0,0,0; 3,0,0,1,0; 6,0.5,0,1,1.5'");
  ASSERT_EQ(turning.exit_code, 0) << turning.out;
  EXPECT_NE(turning.out.find("\"status\": \"ok\""), std::string::npos) << turning.out;
  EXPECT_NE(flight_part(flat), flight_part(turning));
  // 0 written out is the default yaw.
  EXPECT_EQ(flight_part(flat), flight_part(quadtune(design + "'0,0,0,0,0; 3,0,0,1,0; 6,0.5,0,1'")));
}

TEST(Cli, TrajectoryUsageErrorsNameTheOptionAndWhatIsAllowed) {
  struct Case {
    std::string args;
    std::vector<std::string> expect;
  };
  const std::string config = temp_file("trajectory_both.ini", "trajectory = step\n");
  for (const Case& c : std::initializer_list<Case>{
           {"simulate --trajectory step --waypoints '0,0,0,0; 1,0,0,1'",
            {"options 'trajectory' = 'step' and 'waypoints' = '0,0,0,0; 1,0,0,1' are both given"}},
           {"simulate --config " + config + " --waypoints '0,0,0,0; 1,0,0,1'",
            {"'trajectory'", "'waypoints'", "both given"}},
           {"simulate --trajectory circel",
            {"option 'trajectory' = 'circel'", "did you mean 'circle'",
             "handout, step, circle, figure8, lissajous, random, file"}},
           {"simulate --trajectory circle:radius=-1", {"option 'trajectory'", "(0, 100]"}},
           {"simulate --trajectory circle:laps=1000:segment=3600", {"times must be in [0, 3600]"}},
           {"simulate --trajectory file:/nonexistent/t.csv",
            {"/nonexistent/t.csv", "cannot be read"}},
           {"simulate --time-scale 0", {"option 'time-scale' = '0'", "[0.01, 100]"}},
           {"simulate --time-scale 60", {"option 'time-scale' = 60", "times must be in [0, 3600]"}},
           {"simulate --time-scale 55 --hold 30", {"option 'hold' = 30", "at most 3600 s"}},
           {"simulate --waypoints '0,0,0,0,0,0; 1,0,0,1'",
            {"option 'waypoints'", "not four or five"}},
           {"simulate --waypoints '0,0,0,0,2000; 1,0,0,1'",
            {"option 'waypoints'", "yaws must be in"}},
       }) {
    const CommandResult r = quadtune(c.args);
    EXPECT_EQ(r.exit_code, 2) << c.args << "\n" << r.out;
    for (const std::string& e : c.expect) {
      EXPECT_NE(r.out.find(e), std::string::npos) << c.args << "\n" << r.out;
    }
  }
}

// A tune records its trajectory so that --resume and simulate --config scenario.ini fly it again
// from any folder: a file given by a relative path is stored by its absolute one.
TEST(Cli, TheRunFolderRecordsTheTrajectoryWithAnAbsolutePath) {
  const auto dir = std::filesystem::temp_directory_path() / "quadtune_cli_trajectory_file";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir / "elsewhere");
  std::ofstream(dir / "up.csv") << "t,x,y,z,yaw\n0,0,0,0\n1,0,0,0.3,0.2\n";
  const std::string run = (dir / "run").string();
  const CommandResult tune = quadtune::testing::run_quadtune(
      "tune --preset handout --plant design --hold 2 --trajectory file:up.csv:time-scale=2 "
      "--time-scale 0.5 --free kp,kd,k1 --scenarios 1 --validation-plants 2 --budget 40 --out " +
          run,
      quadtune::testing::Captured::kStdoutAndStderr, dir);
  ASSERT_EQ(tune.exit_code, 0) << tune.out;
  const std::string absolute = "trajectory = file:" + (dir / "up.csv").string() + ":time-scale=2\n";
  for (const char* file : {"config.ini", "scenario.ini", "validation.ini"}) {
    const std::string text = read_text(run + "/" + file);
    EXPECT_NE(text.find(absolute), std::string::npos) << file << "\n" << text;
    EXPECT_NE(text.find("time-scale = 0.5\n"), std::string::npos) << file << "\n" << text;
  }
  const std::string flags = " --json --gains " + run + "/best_gains.ini";
  const CommandResult again = quadtune::testing::run_quadtune(
      "simulate --config " + run + "/scenario.ini" + flags,
      quadtune::testing::Captured::kStdoutAndStderr, dir / "elsewhere");
  ASSERT_EQ(again.exit_code, 0) << again.out;
  EXPECT_NE(again.out.find("\"flight_duration_s\": 3"), std::string::npos) << again.out;
  const CommandResult direct = quadtune::testing::run_quadtune(
      "simulate --plant design --hold 2 --trajectory file:up.csv:time-scale=2 --time-scale 0.5" +
          flags,
      quadtune::testing::Captured::kStdoutAndStderr, dir);
  EXPECT_EQ(flight_part(again), flight_part(direct));
  // The validation sweep re-flown from its folder gives validation.csv's rows.
  const CommandResult sweep =
      quadtune::testing::run_quadtune("sweep --config validation.ini --out check.csv",
                                      quadtune::testing::Captured::kStdoutAndStderr, run);
  ASSERT_EQ(sweep.exit_code, 0) << sweep.out;
  const std::string rows = read_text(run + "/validation.csv");
  const std::string check = read_text(run + "/check.csv");
  EXPECT_EQ(rows.substr(rows.find("\npoint,")), check.substr(check.find("\npoint,")));
}

}  // namespace

namespace {

std::string file_text(const std::filesystem::path& path) {
  std::ifstream in(path);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// The robust preset is the default; the handout preset sets nothing, so that it is the earlier
// default; the command line and --config files win over a preset; config.ini records every value
// a preset set, so that a folder re-runs without it.
TEST(Cli, PresetsSitBeneathTheCommandLine) {
  const auto dir = std::filesystem::temp_directory_path() / "quadtune_cli_presets";
  std::filesystem::remove_all(dir);
  const std::string small =
      " --plant design --hold 1 --waypoints '0,0,0,0; 1,0,0,0.3' --free kp --budget 24 "
      "--validation-plants 1 --out ";
  const auto robust = quadtune::testing::run_quadtune(
      "tune --scenarios 3 --validation-trajectories 1 --validation-wide-plants 1" + small +
      (dir / "robust").string());
  ASSERT_EQ(robust.exit_code, 0) << robust.out;
  // Three tables: the nominal plant, it with sensor noise, the training mean; the held-out
  // trajectory and wide plant are counted in the verdict, not tabled as the nominal plant.
  std::size_t tables = 0;
  for (auto at = robust.out.find("\n  status "); at != std::string::npos;
       at = robust.out.find("\n  status ", at + 1)) {
    ++tables;
  }
  EXPECT_EQ(tables, 3u) << robust.out;
  const std::string config = file_text(dir / "robust" / "config.ini");
  for (const char* line :
       {"preset = robust\n", "structure = flight-stack\n", "tracking-scales = reference\n",
        "max-commanded-tilt = vehicle\n", "scenarios = 3\n", "validation-trajectories = 1\n"}) {
    EXPECT_NE(config.find(line), std::string::npos) << line << config;
  }
  EXPECT_NE(file_text(dir / "robust" / "best_gains.ini").find("allocation = desaturate"),
            std::string::npos);
  const auto handout = quadtune::testing::run_quadtune("tune --preset handout --scenarios 3" +
                                                       small + (dir / "handout").string());
  ASSERT_EQ(handout.exit_code, 0) << handout.out;
  const std::string earlier = file_text(dir / "handout" / "config.ini");
  EXPECT_EQ(earlier.find("structure ="), std::string::npos) << earlier;
  EXPECT_NE(earlier.find("max-commanded-tilt = 40\n"), std::string::npos) << earlier;
  EXPECT_NE(earlier.find("tracking-scales = fixed\n"), std::string::npos) << earlier;
  EXPECT_EQ(file_text(dir / "handout" / "best_gains.ini").find("allocation"), std::string::npos);
  // An unknown preset is a usage error naming the choices.
  const auto unknown =
      quadtune::testing::run_quadtune("tune --preset fast" + small + (dir / "unknown").string());
  EXPECT_EQ(unknown.exit_code, 2);
  EXPECT_NE(unknown.out.find("robust"), std::string::npos) << unknown.out;
  std::filesystem::remove_all(dir);
}

// The number after "key": in a JSON text (the first occurrence after `from`), or NaN.
double json_number(const std::string& json, const std::string& key, std::size_t from = 0) {
  const std::size_t at = json.find("\"" + key + "\":", from);
  if (at == std::string::npos) return std::nan("");
  return std::stod(json.substr(at + key.size() + 3));  // stod skips the space after the colon.
}

// The field of `column` in the first data row of a CSV with comment lines.
std::string first_row_field(const std::string& csv, const std::string& column) {
  std::stringstream in(csv);
  std::string header, row;
  while (std::getline(in, header) && header.rfind('#', 0) == 0) {
  }
  std::getline(in, row);
  std::stringstream names(header), values(row);
  for (std::string name, value;
       std::getline(names, name, ',') && std::getline(values, value, ',');) {
    if (name == column) return value;
  }
  return "";
}

// The command of scenario.ini's line that flies a tune's published set (its "quadtune " dropped,
// the file named by its path in `run`); "" when the file has no such line.
std::string published_set_command(const std::string& run) {
  const std::string ini = file_text(run + "/scenario.ini");
  const std::string marker = "# the tune's published set: quadtune ";
  const std::size_t line = ini.find(marker);
  if (line == std::string::npos) return "";
  std::string command =
      ini.substr(line + marker.size(), ini.find('\n', line) - line - marker.size());
  return command.replace(command.find("scenario.ini"), 12, run + "/scenario.ini");
}

// One flight, one cost: a tune on its nominal plant alone prices a set as simulate --config
// scenario.ini and a sweep of it do, the nominal saturation budget included: the published set
// (as the handout preset flies it, the seed's structure) and, with the robust preset's reference
// tracking scales, the best set.
TEST(Cli, TuneSimulateAndSweepGiveOneFlightOneCost) {
  const auto dir = std::filesystem::temp_directory_path() / "quadtune_cli_one_cost";
  std::filesystem::remove_all(dir);
  const std::string flight =
      "--plant design --hold 1 --waypoints '0,0,0,0; 1,0,0,0.6; 2,0.5,0,0.6' --free kp,kd "
      "--algo bobyqa --budget 40 --scenarios 1 --validation-plants 0 --refine none "
      "--nominal-saturation-limit 0 ";
  const std::string handout = (dir / "handout").string();
  const CommandResult tune = quadtune("tune --preset handout " + flight + "--out " + handout);
  ASSERT_EQ(tune.exit_code, 0) << tune.out;
  const std::string summary = file_text(handout + "/summary.json");
  const std::size_t published = summary.find("\"published\":");
  ASSERT_NE(published, std::string::npos) << summary;
  // The budget binds: without it simulate's cost would be the terms alone.
  EXPECT_GT(json_number(summary, "cost_nominal_saturation_excess", published), 0.0) << summary;
  const std::string scenario = " --config " + handout + "/scenario.ini";
  const CommandResult refly = quadtune("simulate" + scenario + " --gains published --json");
  ASSERT_EQ(refly.exit_code, 0) << refly.out;
  EXPECT_EQ(json_number(refly.out, "cost"), json_number(summary, "published_cost")) << refly.out;
  EXPECT_EQ(json_number(refly.out, "cost_nominal_saturation_excess"),
            json_number(summary, "cost_nominal_saturation_excess", published));
  const std::string table = (dir / "sweep.csv").string();
  const CommandResult sweep =
      quadtune("sweep" + scenario + " --vary gains=published --out " + table);
  ASSERT_EQ(sweep.exit_code, 0) << sweep.out;
  EXPECT_EQ(std::stod(first_row_field(file_text(table), "cost")),
            json_number(summary, "published_cost"));
  // The table prints the cost of the tune's report, the budget among its terms.
  const CommandResult text = quadtune("simulate" + scenario);
  const std::size_t at = tune.out.find("published set cost ");
  ASSERT_NE(at, std::string::npos) << tune.out;
  const std::string cost = tune.out.substr(at + 19, tune.out.find_first_of(":\n", at) - at - 19);
  EXPECT_NE(text.out.find("cost              " + cost + " ("), std::string::npos) << cost << "\n"
                                                                                  << text.out;
  EXPECT_NE(text.out.find("nominal saturation budget "), std::string::npos) << text.out;

  const std::string robust = (dir / "robust").string();
  const CommandResult reference = quadtune("tune " + flight + "--out " + robust);
  ASSERT_EQ(reference.exit_code, 0) << reference.out;
  const std::string tuned = file_text(robust + "/summary.json");
  const CommandResult best = quadtune("simulate --config " + robust +
                                      "/scenario.ini --json --gains " + robust + "/best_gains.ini");
  ASSERT_EQ(best.exit_code, 0) << best.out;
  EXPECT_EQ(json_number(best.out, "cost"), json_number(tuned, "best_cost")) << best.out;
  // The robust preset's structure is not the seed's: its published set flies the seed's, every
  // field the preset sets undone, as scenario.ini says.
  const std::string command = published_set_command(robust);
  ASSERT_FALSE(command.empty()) << file_text(robust + "/scenario.ini");
  EXPECT_NE(command.find("--structure seed"), std::string::npos) << command;
  EXPECT_NE(command.find("--drag-feedforward 0"), std::string::npos) << command;
  const CommandResult seed = quadtune(command + " --json");
  ASSERT_EQ(seed.exit_code, 0) << seed.out;
  EXPECT_EQ(json_number(seed.out, "cost"), json_number(tuned, "published_cost")) << seed.out;
  std::filesystem::remove_all(dir);
}

// The published set a run flies beside its own is the seed's design whatever law, gains and
// structure the run's options give; scenario.ini's line that flies it undoes each of them.
TEST(Cli, ScenarioIniFliesThePublishedSetAsTheRunDid) {
  const auto dir = std::filesystem::temp_directory_path() / "quadtune_cli_published_line";
  std::filesystem::remove_all(dir);
  const std::string out = (dir / "tune").string();
  const CommandResult tune = quadtune(
      "tune --preset handout --plant design --hold 1 --waypoints '0,0,0,0; 1,0,0,0.6; 2,0.5,0,0.6' "
      "--controller sigmoid --kp 30 --drag-feedforward 5 --free kp,kd --algo bobyqa --budget 40 "
      "--scenarios 1 --validation-plants 0 --refine none --plot false --out " +
      out);
  ASSERT_EQ(tune.exit_code, 0) << tune.out;
  const std::string command = published_set_command(out);
  ASSERT_FALSE(command.empty()) << file_text(out + "/scenario.ini");
  for (const char* undone : {"--controller seed", "--kp 40", "--drag-feedforward 0"}) {
    EXPECT_NE(command.find(undone), std::string::npos) << undone << " in " << command;
  }
  const CommandResult published = quadtune(command + " --json");
  ASSERT_EQ(published.exit_code, 0) << published.out;
  EXPECT_EQ(json_number(published.out, "cost"),
            json_number(file_text(out + "/summary.json"), "published_cost"))
      << published.out;
  std::filesystem::remove_all(dir);
}

// On a terminal (script(1) gives the command one) bench shows which part it times, how far it is
// and the time left in the part, on stderr; in a pipe it does not.
TEST(Cli, BenchShowsItsProgressOnATerminal) {
  if (std::system("command -v script >/dev/null 2>&1") != 0) GTEST_SKIP() << "no script(1)";
  const std::string bench =
      "bench --repetitions 2 --scaling-pairs 1 --tune-evaluations 2 --tune-scenarios 1 "
      "--robust-tune-fraction 0.001 --default-tune-fraction 0.001";
  const std::string out =
      quadtune::testing::run_shell("script -qec '" + std::string(QUADTUNE_BINARY) + " " + bench +
                                   "' /dev/null")
          .out;
  for (const char* part : {"\r  bench part 1 of 8, laws of --controller",
                           "\r  bench part 2 of 8, rollouts and their phases, 1 of 2 done", "ETA ",
                           "bench part 6 of 8, robust tune", "bench part 7 of 8, the default tune",
                           "bench part 8 of 8, Python's Problem.evaluate"}) {
    EXPECT_NE(out.find(part), std::string::npos) << part << "\n" << out;
  }
  EXPECT_NE(out.find("peak memory"), std::string::npos) << out;  // The report, after the line.
  const CommandResult piped = quadtune(bench);
  ASSERT_EQ(piped.exit_code, 0) << piped.out;
  EXPECT_EQ(piped.out.find("bench part"), std::string::npos) << piped.out;
}

}  // namespace
