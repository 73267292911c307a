// Bad input to the quadtune binary, one test per kind of mistake: every one exits 2 (usage) before
// any work starts, with one line on stderr that names the option or key, the value and what is
// allowed; nothing crashes, aborts or escapes as an uncaught exception.
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "tests/run_quadtune.h"

namespace {

namespace fs = std::filesystem;

using quadtune::testing::CommandResult;

// stderr alone: the one-line message is what is under test.
CommandResult quadtune(const std::string& args) {
  return quadtune::testing::run_quadtune(args, quadtune::testing::Captured::kStderrOnly);
}

fs::path scratch() {
  const fs::path dir = fs::temp_directory_path() / "quadtune_cli_errors_test";
  fs::create_directories(dir);
  return dir;
}

std::string file(const std::string& name, const std::string& contents) {
  const fs::path path = scratch() / name;
  std::ofstream(path, std::ios::binary) << contents;
  return path.string();
}

// A short flight keeps the few commands that get past validation fast.
const std::string kShort = " --plant design --hold 0 --waypoints '0,0,0,0; 0.2,0,0,0.1'";

struct Case {
  std::string args;
  std::vector<std::string> expect;  // Substrings of the one line on stderr.
};

void expect_usage_errors(std::initializer_list<Case> cases) {
  for (const Case& c : cases) {
    const CommandResult r = quadtune(c.args);
    ASSERT_TRUE(r.exited) << c.args << ": killed by a signal\n" << r.out;
    EXPECT_EQ(r.exit_code, 2) << c.args << "\n" << r.out;
    // One line: the message and its newline.
    EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 1) << c.args << "\n" << r.out;
    EXPECT_EQ(r.out.rfind("quadtune ", 0), 0u) << c.args << "\n" << r.out;
    for (const std::string& piece : c.expect) {
      EXPECT_NE(r.out.find(piece), std::string::npos)
          << c.args << "\nexpected: " << piece << "\ngot: " << r.out;
    }
  }
}

TEST(CliErrors, UnknownOptionsAndKeysSuggestTheNearest) {
  const std::string config = file("unknown.ini", "plant = design\nkdd = 5\n");
  const std::string dashed = file("dashed.ini", "--kd = 5\n");
  const std::string cli_key = file("cli_key.ini", "out = somewhere\n");
  expect_usage_errors({
      {"simulate --lamda1 3", {"unknown option 'lamda1'", "did you mean 'lambda1'"}},
      {"simulate -kd 5", {"unknown option '-kd': long options take two dashes, as --kd"}},
      {"tune --budjet 5", {"unknown option 'budjet'", "did you mean 'budget'"}},
      {"simulate --zzzzzz 1", {"unknown option 'zzzzzz'", "see --help"}},
      {"simulate --config " + config, {"line 2", "unknown key 'kdd'", "did you mean 'kd'"}},
      {"simulate --config " + dashed, {"line 1", "'--kd'", "without '--'"}},
      {"tune --config " + cli_key, {"line 1", "'out'", "command-line option"}},
      {"fly", {"unknown command 'fly'", "tune, simulate, optbench"}},
      {"simluate", {"unknown command 'simluate' (did you mean 'simulate'?)", "commands: tune"}},
  });
}

TEST(CliErrors, WrongTypesNameTheOptionTheValueAndTheType) {
  expect_usage_errors({
      {"simulate --kd five", {"option 'kd' = 'five'", "must be a finite number >= 0"}},
      {"tune --budget 1e3", {"option 'budget' = '1e3'", "must be an integer in [1, 1000000000]"}},
      {"tune --scenarios 2.5", {"option 'scenarios' = '2.5'", "integer"}},
      {"tune --no-ties maybe", {"option 'no-ties' = 'maybe'", "true or false"}},
      {"simulate --seed -3", {"option 'seed' = '-3'", "unsigned integer"}},
      {"simulate --kd ''", {"option 'kd' = ''", "finite number"}},
      {"simulate --plant gazebo", {"option 'plant' = 'gazebo'", "'crazys', 'design'"}},
      {"tune --algo simplex", {"option 'algo' = 'simplex'", "'cmaes'", "'bobyqa'"}},
      {"tune --aggregate median", {"option 'aggregate' = 'median'", "'mean', 'worst' or 'cvar'"}},
      {"tune --noise-streams fresh", {"option 'noise-streams' = 'fresh'", "'per-candidate'"}},
      {"tune --free kp,kz", {"option 'free' = 'kp,kz'", "comma list of gains"}},
      {"tune --free kp,kdd",
       {"option 'free' = 'kp,kdd'", "entry 'kdd' is not a gain (did you mean 'kd'?)"}},
      {"tune --free kp,,kd", {"option 'free' = 'kp,,kd'", "an entry is empty"}},
      {"optbench --function bowl", {"option 'function' = 'bowl'", "'rosenbrock'"}},
  });
}

TEST(CliErrors, NonFiniteNumbersAreRefusedEverywhere) {
  // Boost's lexical_cast reads these as doubles; every option must refuse them.
  const std::string config = file("nan.ini", "plant = design\nmass-scale = nan\n");
  const std::string gains =
      file("inf_gains.ini",
           "kp = 40\nkd = inf\nk1 = 15\nk2 = 100\nk3 = 100\nk4 = 10\nlambda1 = 7\nlambda2 = 15\n"
           "lambda3 = 15\nlambda4 = 5\nb1 = 1\nb2 = 1\nb3 = 1\nb4 = 1\n");
  expect_usage_errors({
      {"simulate --kd nan", {"option 'kd' = 'nan'", "finite number"}},
      {"simulate --kp inf", {"option 'kp' = 'inf'", "finite number"}},
      {"simulate --wind-x -inf", {"option 'wind-x' = '-inf'", "[-100, 100]"}},
      {"simulate --hold 1e999", {"option 'hold' = '1e999'", "[0, 3600]"}},
      {"simulate --max-tilt NaN", {"option 'max-tilt' = 'NaN'", "(0, 90]"}},
      {"simulate --weight-tracking infinity", {"option 'weight-tracking'", "[0, 1000000]"}},
      {"tune --cvar-alpha nan", {"option 'cvar-alpha' = 'nan'", "(0, 1]"}},
      {"tune --bounds kd=nan:5", {"option 'bounds' = 'kd=nan:5'", "finite numbers"}},
      {"optbench --target inf", {"option 'target' = 'inf'", "finite number"}},
      {"simulate --waypoints '0,0,0,0; nan,1,0,1'", {"option 'waypoints'", "field 1 = 'nan'"}},
      {"simulate --config " + config, {"line 2", "key 'mass-scale' = 'nan'", "[0.01, 100]"}},
      {"simulate --gains " + gains, {"gains file", "line 2", "key 'kd' = 'inf'", ">= 0"}},
  });
}

TEST(CliErrors, OutOfRangeValuesSayWhatIsAllowed) {
  expect_usage_errors({
      {"simulate --kd -1", {"option 'kd' = '-1'", ">= 0"}},
      {"simulate --b2 0", {"option 'b2' = '0'", "> 0"}},
      {"tune --bounds kd=5:1", {"option 'bounds' = 'kd=5:1'", "0 < LOWER < UPPER"}},
      {"tune --bounds kd=0.5:20 --bounds kd=1:2", {"option 'bounds' = 'kd=1:2'", "once"}},
      {"tune --bounds kd=2:5", {"option 'bounds'", "kd = 1", "[2, 5]"}},
      {"simulate --waypoints '0,0,0,0; 5,0,0,1; 4,1,0,1'",
       {"option 'waypoints'", "waypoint 2", "strictly increase"}},
      {"simulate --waypoints '0,0,0,0'", {"option 'waypoints'", "at least two"}},
      {"simulate --waypoints '0,0,0; 1,1,1,1'", {"option 'waypoints'", "not four"}},
      {"simulate --plant-step 0.002", {"plant-step = 0.002", "control period"}},
      {"simulate --plant-step 0.0007", {"plant-step = 0.0007", "whole steps"}},
      {"simulate --hold 3590", {"option 'hold' = 3590", "at most 3600 s"}},
      {"simulate --control-delay 99999999999999999999",
       {"option 'control-delay' = '99999999999999999999'", "[0, 50]"}},
      {"simulate --mass-scale 0", {"option 'mass-scale' = '0'", "[0.01, 100]"}},
      {"tune --threads 0", {"option 'threads' = '0'", "[1, 1024]"}},
      {"tune --refine-step 1.5", {"option 'refine-step' = '1.5'", "[0, 1]"}},
      {"tune --refine none --refine-step 0.02", {"option 'refine-step' = 0.02", "no refinement"}},
      {"tune --refine simplex", {"option 'refine'", "cmaes"}},
      {"tune --budget 0", {"option 'budget' = '0'", "[1, 1000000000]"}},
      {"tune --budget -5", {"option 'budget' = '-5'", "[1, 1000000000]"}},
      {"tune --budget 99999999999999999999", {"option 'budget' = '99999999999999999999'"}},
      {"tune --scenarios 0", {"option 'scenarios' = '0'", "[1, 10000]"}},
      {"tune --scenarios 4 --budget 3", {"option 'budget' = 3", "at least 5"}},
      {"tune --scenarios 4 --polish --polish-share 0.5 --budget 6",
       {"option 'budget' = 6", "polish share"}},
      {"tune --polish-share 1", {"option 'polish-share' = '1'", "(0, 1)"}},
      // The handout preset's weights: the bound depends on them.
      {"tune --preset handout --failure-base 0 --failure-per-unflown 0",
       {"option failure-base = 0", "must be at least 505400", "never costs less than a flown one"}},
      {"simulate --failure-base 505399.5",
       {"option failure-base = 505399.5", "must be at least 505400"}},
      {"simulate --constraint-base 5399", {"option constraint-base = 5399", "must be at least 5400"}},
      {"simulate --max-commanded-tilt 50 --max-commanded-tilt-peak 45",
       {"option 'max-commanded-tilt-peak' = 45", "at least max-commanded-tilt = 50"}},
      {"optbench --dim 100000000", {"option 'dim' = '100000000'", "[1, 1000]"}},
      {"optbench --function rosenbrock --dim 1", {"option 'dim' = 1", "rosenbrock"}},
      {"optbench --max-evaluations -1", {"option 'max-evaluations' = '-1'", "[0, 1000000000]"}},
      {"optbench --seeds 0", {"option 'seeds' = '0'", "[1, 10000]"}},
  });
}

TEST(CliErrors, BadConfigAndGainsFilesNameTheFileAndTheLine) {
  const fs::path folder = scratch() / "a_folder.ini";
  fs::create_directories(folder);
  std::string garbage = "plant = design\n";
  for (int i = 0; i < 256; ++i) garbage += static_cast<char>((i * 37) % 256);
  const std::string binary = file("binary.ini", garbage);
  const std::string no_equals = file("no_equals.ini", "plant = design\nkd 5\n");
  const std::string empty_value = file("empty_value.ini", "kd =\n");
  const std::string twice = file("twice.ini", "kd = 5\nplant = design\nkd = 6\n");
  const std::string section = file("section.ini", "[flight]\nkd = 5\n");
  const std::string wind_1 = file("wind_1.ini", "wind-x = 0.1\n");
  const std::string wind_2 = file("wind_2.ini", "plant = design\nwind-x = 0.2\n");
  const std::string bounds_1 = file("bounds_1.ini", "bounds = kd=0.5:20\n");
  const std::string bounds_2 = file("bounds_2.ini", "bounds = kp=1:100\n");
  const std::string no_key = file("no_key.ini", "= 5\n");
  const std::string huge = file("huge.ini", std::string(2 << 20, '#'));
  const std::string bad_gain = file("bad_gain.ini", "kp = 40\nkd = -1\n");
  const std::string word_gain = file("word_gain.ini", "kp = forty\n");
  const std::string partial = file("partial.ini", "kp = 40\n");
  expect_usage_errors({
      {"simulate --config /nonexistent/flight.ini",
       {"config file '/nonexistent/flight.ini'", "does not exist"}},
      {"simulate --config " + folder.string(), {"config file", "is a folder, not a file"}},
      {"simulate --config " + binary, {"line 2", "control byte", "a config file is text"}},
      {"simulate --config " + no_equals, {"line 2", "'kd 5'", "not a 'key = value' line"}},
      {"simulate --config " + empty_value, {"line 1", "key 'kd' = ''", "finite number"}},
      {"simulate --config " + twice, {"line 3", "key 'kd' is given again (first on line 1)"}},
      {"simulate --config " + wind_1 + " --config " + wind_2,
       {"config file '" + wind_2 + "' line 2: key 'wind-x' is set again",
        "(first in config file '" + wind_1 + "' line 1)", "one config file only"}},
      {"tune --config " + bounds_1 + " --config " + bounds_2,
       {"config file '" + bounds_2 + "' line 1: key 'bounds' is set again"}},
      {"simulate --config " + section, {"line 1", "section header"}},
      {"simulate --config " + no_key, {"line 1", "no key before '='"}},
      {"simulate --config " + huge, {"larger than 1048576 bytes"}},
      {"simulate --gains " + bad_gain, {"gains file", "line 2", "key 'kd' = '-1'", ">= 0"}},
      {"simulate --gains " + word_gain, {"gains file", "line 1", "key 'kp' = 'forty'"}},
      {"simulate --gains " + partial, {"gains file", "lacks kd", "all 14 gains"}},
      {"simulate --gains /nonexistent/gains.ini", {"gains file '/nonexistent/gains.ini'"}},
      {"simulate --gains " + folder.string(), {"gains file", "is a folder"}},
      {"simulate --gains ''", {"option 'gains' = ''", "'published' or a gains file"}},
  });
}

TEST(CliErrors, UnwritableOutputsAreUsageErrorsBeforeAnyWork) {
  // Root ignores permissions, so the unwritable places are under a regular file and in /proc.
  const std::string regular = file("regular_file", "not a folder\n");
  expect_usage_errors({
      {"tune --out " + regular + kShort, {"option 'out'", regular, "folder"}},
      {"tune --out " + regular + "/sub" + kShort, {"option 'out'", "cannot create the folder"}},
      {"tune --out /proc/quadtune_out" + kShort, {"option 'out' = '/proc/quadtune_out'"}},
      {"tune --out /proc" + kShort, {"option 'out' = '/proc'", "writable folder"}},
      {"tune --out ''" + kShort, {"option 'out' = ''"}},
      {"simulate --trace " + scratch().string() + kShort, {"option 'trace'", "is a folder"}},
      {"simulate --trace " + regular + "/trace.csv" + kShort,
       {"option 'trace'", "writable folder"}},
  });
  EXPECT_TRUE(fs::is_regular_file(regular));
}

// A command that writes one file does not replace one that exists (a trace over a run's
// best_gains.ini) unless --overwrite says so; each refuses before any work.
TEST(CliErrors, AnExistingFileIsReplacedOnlyWithOverwrite) {
  const std::string kept = file("kept.ini", "kept\n");
  const std::string exists = "'" + kept + "': the file exists; give --overwrite to replace it";
  expect_usage_errors({
      {"simulate --trace " + kept + kShort, {"option 'trace' = " + exists}},
      {"sweep --vary kd=1,2 --out " + kept + kShort, {"option 'out' = " + exists}},
      {"export --format json --out " + kept, {"option 'out' = " + exists}},
      {"pareto --pick " + scratch().string() + " --out " + kept, {"option 'out' = " + exists}},
      {"identify --trace " + kept + " --out " + kept, {"option 'out' = " + exists}},
  });
  EXPECT_EQ(quadtune::testing::read_file_bytes(kept), "kept\n");
  for (const std::string& replace :
       {"simulate --trace " + kept + kShort, "sweep --vary kd=1,2 --out " + kept + kShort,
        "export --format json --out " + kept}) {
    const CommandResult r = quadtune(replace + " --overwrite");
    EXPECT_EQ(r.exit_code, 0) << replace << "\n" << r.out;
  }
  EXPECT_EQ(quadtune::testing::read_file_bytes(kept).rfind("{\n  \"kp\": 40.0,", 0), 0u);
}

TEST(CliErrors, PositionalArgumentsRepeatsAndMissingValues) {
  expect_usage_errors({
      {"simulate design", {"unexpected argument 'design'"}},
      {"simulate --kd 1 --kd 2", {"option 'kd' is given twice ('1', then '2')"}},
      {"simulate --json --json", {"option 'json'", "more than once"}},
      {"simulate --json=yes", {"option 'json' takes no value"}},
      {"simulate --kd", {"option 'kd' needs a value", "finite number"}},
      {"simulate --waypoints \"$(printf '0,0,0,0;\\n1,0,0,1')\"",
       {"option 'waypoints'", "control"}},
  });
}

TEST(CliErrors, ResumeTakesNoOtherOptions) {
  const fs::path empty = scratch() / "empty_run";
  fs::create_directories(empty);
  expect_usage_errors({
      {"tune --resume " + empty.string() + " --budget 5", {"option 'budget'", "--resume"}},
      {"tune --resume /nonexistent/run", {"option 'resume'", "nothing to resume"}},
      {"tune --resume " + empty.string(), {"option 'resume'", "nothing to resume", "config.ini"}},
      {"tune --resume " + file("not_a_folder", "x"), {"option 'resume'", "output folder"}},
  });
}

// A folder of the other command is named as such, not read key by key as this command's config.
TEST(CliErrors, ResumingAFolderOfTheOtherCommandSaysWhatItHolds) {
  const fs::path pareto = scratch() / "a_pareto_run", tune = scratch() / "a_tune_run";
  fs::create_directories(pareto);
  fs::create_directories(tune);
  std::ofstream(pareto / "config.ini") << "# quadtune pareto options\nalgo = nsga2\n";
  std::ofstream(tune / "config.ini") << "# quadtune tune options\nalgo = cmaes\n";
  expect_usage_errors({
      {"tune --resume " + pareto.string(),
       {"this folder holds a pareto run, not a tune run", "quadtune pareto --resume"}},
      {"pareto --resume " + tune.string(),
       {"this folder holds a tune run, not a pareto run", "quadtune tune --resume"}},
  });
}

// Why a file cannot be read: a loop of symbolic links is not a missing file, a folder given as a
// trace is not a trace without a header, and a plant file's unknown key lists the plant-file keys
// (--help lists only the command's).
TEST(CliErrors, AFileThatCannotBeReadSaysWhy) {
  const fs::path a = scratch() / "loop_a", b = scratch() / "loop_b";
  fs::remove(a);
  fs::remove(b);
  fs::create_symlink(b, a);
  fs::create_symlink(a, b);
  const fs::path dangling = scratch() / "dangling_link";
  fs::remove(dangling);
  fs::create_symlink(scratch() / "nothing_here", dangling);
  const std::string loop = "cannot be read: it is a loop of symbolic links";
  expect_usage_errors({
      {"simulate --gains " + a.string(), {"gains file '" + a.string() + "' " + loop}},
      {"simulate --config " + a.string(), {"config file", loop}},
      {"simulate --plant-file " + a.string(), {"plant file", loop}},
      {"identify --trace " + a.string(), {"trace '" + a.string() + "' " + loop}},
      {"identify --trace " + scratch().string(), {"is a folder, not a file"}},
      {"simulate --config " + dangling.string(), {"is a symbolic link to nothing"}},
      {"simulate --plant-file " + file("unknown_key.ini", "dynamics = design\nzzzzzz = 1\n"),
       {"line 2: unknown key 'zzzzzz'; the keys it may hold: dynamics, mass,", "rotor-height"}},
  });
}

}  // namespace
