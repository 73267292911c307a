// The held-out validation of a tune, through the binary: it is the sweep validation.ini
// describes, its plants are not the training plants, and a short run of the default tune keeps
// the commanded-tilt constraint.
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "tests/run_quadtune.h"

namespace {

namespace fs = std::filesystem;
using quadtune::testing::CommandResult;
using quadtune::testing::read_file_bytes;
using quadtune::testing::run_quadtune;

fs::path fresh_folder(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / "quadtune_validation_test" / name;
  fs::remove_all(dir);
  fs::create_directories(dir.parent_path());
  return dir;
}

// The rows of a CSV without its comment lines.
std::vector<std::string> data_lines(const fs::path& path) {
  std::stringstream in(read_file_bytes(path));
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) {
    if (!line.empty() && line[0] != '#') lines.push_back(line);
  }
  return lines;
}

// The number after "key": in a JSON text (the first occurrence after `from`), or -1.
double json_number(const std::string& json, const std::string& key, std::size_t from = 0) {
  const std::string tag = "\"" + key + "\":";
  const std::size_t at = json.find(tag, from);
  if (at == std::string::npos) return -1.0;
  try {
    return std::stod(json.substr(at + tag.size()));  // stod skips the space after the colon.
  } catch (const std::exception&) {
    return -1.0;
  }
}

class Validation : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    // ctest runs each test of the suite in a process of its own, in parallel: each process flies
    // the tune into a folder of its own.
    dir_ = fresh_folder("tune_" + std::to_string(::getpid()));
    const CommandResult r = run_quadtune(
        "tune --budget 240 --scenarios 3 --validation-plants 4 --validation-trajectories 3 "
        "--validation-wide-plants 2 --seed 7 --out " +
        dir_.string());
    ASSERT_EQ(r.exit_code, 0) << r.out;
    out_ = r.out;
  }
  static void TearDownTestSuite() { fs::remove_all(dir_); }
  static fs::path dir_;
  static std::string out_;
};
fs::path Validation::dir_;
std::string Validation::out_;

TEST_F(Validation, IsTheSweepItsConfigDescribes) {
  const fs::path check = dir_ / "check.csv";
  const CommandResult r = run_quadtune("sweep --config validation.ini --out check.csv",
                                       quadtune::testing::Captured::kStdoutAndStderr, dir_);
  ASSERT_EQ(r.exit_code, 0) << r.out;
  const std::vector<std::string> validation = data_lines(dir_ / "validation.csv");
  // The best and the published set on the nominal plant, the nominal plant with sensor noise,
  // the four held-out plants, three held-out trajectories and two wide plants: a header and 22
  // rows.
  ASSERT_EQ(validation.size(), 23u);
  EXPECT_EQ(validation, data_lines(check));
  fs::remove(check);
}

TEST_F(Validation, FliesPlantsTheTrainingNeverSaw) {
  // The training plants of the same seed, as sweep draws them.
  const fs::path training = dir_.parent_path() / "training.csv";
  fs::remove(training);
  const CommandResult r =
      run_quadtune("sweep --vary gains=published --scenarios 6 --per-scenario --seed 7 --out " +
                   training.string());
  ASSERT_EQ(r.exit_code, 0) << r.out;
  const std::vector<std::string> train = data_lines(training),
                                 held_out = data_lines(dir_ / "validation.csv");
  // scenario_mass_scale is the 5th column: the perturbed plants share none.
  auto mass = [](const std::string& row) {
    std::stringstream fields(row);
    std::string field;
    for (int i = 0; i < 5; ++i) std::getline(fields, field, ',');
    return field;
  };
  for (std::size_t i = 3; i < held_out.size(); ++i) {
    for (std::size_t j = 3; j < train.size(); ++j) EXPECT_NE(mass(held_out[i]), mass(train[j]));
  }
}

TEST_F(Validation, ReportsItsVerdictAndTheDefaultKeepsTheTiltConstraint) {
  const std::string summary = read_file_bytes(dir_ / "summary.json");
  const std::size_t validation = summary.find("\"validation\"");
  ASSERT_NE(validation, std::string::npos) << summary;
  for (const char* key :
       {"plants", "flown_best", "flown_published", "rms_best_median_m", "rms_published_median_m",
        "saturation_best_median", "saturation_published_median", "dominates_share",
        "violating_best", "violating_published"}) {
    EXPECT_GE(json_number(summary, key, validation), 0.0) << key;
  }
  EXPECT_LE(json_number(summary, "violating_best", validation),
            json_number(summary, "flown_best", validation));
  EXPECT_NE(out_.find("break the commanded-tilt constraint on"), std::string::npos) << out_;
  EXPECT_EQ(json_number(summary, "plants", validation), 4.0);
  EXPECT_NE(out_.find("validation: on 4 held-out plants the tuned gains are"), std::string::npos)
      << out_;
  // The best candidate's flights keep the commanded tilt within the vehicle's sustainable tilt,
  // acos(1 / 1.327) = 41.09 deg, in all but 0.5 % of the control steps, and never above 60 deg.
  const std::size_t best = summary.find("\"best\"");
  EXPECT_LE(json_number(summary, "commanded_tilt_over_limit_fraction", best), 0.005);
  EXPECT_EQ(json_number(summary, "commanded_tilt_over_peak_fraction", best), 0.0);
  const std::size_t nominal = summary.find("\"nominal\"", validation);
  EXPECT_LT(json_number(summary, "commanded_tilt_p99_deg", nominal), 41.1);
  EXPECT_LT(json_number(summary, "commanded_tilt_max_deg", nominal), 60.0);
  // The held-out groups are counted, each case of them once.
  const std::size_t trajectories = summary.find("\"trajectories\"", validation);
  EXPECT_EQ(json_number(summary, "cases", trajectories), 3.0);
  const std::size_t wide = summary.find("\"wide_plants\"", validation);
  EXPECT_EQ(json_number(summary, "cases", wide), 2.0);
}

// Survival first: a best set that crashes where the published set flies is never better, and
// every such case is named, in summary.json and in the verdict.
TEST(ValidationVerdict, NamesEveryCaseTheBestCrashesOnAndThePublishedSetFlies) {
  const fs::path dir = fresh_folder("tune_dead_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  // Roll and pitch laws far too weak to hold the attitude (k2 = k3 = 2, lambda2 = lambda3 = 1,
  // not searched): the vehicle tips over once it moves.
  std::ofstream(dir / "dead.ini") << "kp = 40\nkd = 1\nk1 = 15\nk2 = 2\nk3 = 2\nk4 = 10\n"
                                     "lambda1 = 7\nlambda2 = 1\nlambda3 = 1\nlambda4 = 5\n"
                                     "b1 = 1\nb2 = 1\nb3 = 1\nb4 = 1\n";
  const CommandResult r =
      run_quadtune("tune --gains " + (dir / "dead.ini").string() +
                   " --free kp --algo random --budget 24 --scenarios 3 --validation-plants 2 "
                   "--validation-trajectories 2 --validation-wide-plants 1 --out " +
                   (dir / "run").string());
  ASSERT_EQ(r.exit_code, 0) << r.out;
  EXPECT_NE(r.out.find("WORSE than the published set"), std::string::npos) << r.out;
  // Every group's crash is named by its kind, index and what makes it that case.
  for (const char* name : {"they crash on ", "perturbed 3: mass x",
                           "held_out_trajectory 4: base:", "wide_plant 6: mass x"}) {
    EXPECT_NE(r.out.find(name), std::string::npos) << name << "\n" << r.out;
  }
  const std::string summary = read_file_bytes(dir / "run" / "summary.json");
  EXPECT_NE(summary.find("\"lost\":[\"perturbed 3: mass x"), std::string::npos) << summary;
  EXPECT_NE(summary.find("\"verdict\":\"worse\""), std::string::npos) << summary;
  fs::remove_all(dir);
}

// No verdict without a flight: on a vehicle that cannot lift itself (rotors limited to 1200 rad/s,
// thrust 0.13 N against a weight of 0.29 N) neither set flies a held-out case, and the verdict
// says so and how the flights ended instead of calling either set better.
TEST(ValidationVerdict, NoVerdictWhenNeitherSetFliesAHeldOutCase) {
  const fs::path dir = fresh_folder("tune_grounded_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  std::ofstream(dir / "weak.ini")
      << "dynamics = rigid-body\nmass = 0.03\ninertia-xx = 1.43e-05\ninertia-yy = 1.43e-05\n"
         "inertia-zz = 2.89e-05\narm-length = 0.043\nrotor-inertia = 1.265625e-07\n"
         "thrust-coefficient = 2.3e-08\nmoment-coefficient = 0.0339\nmin-rotor-speed = 0\n"
         "max-rotor-speed = 1200\ngravity = 9.81\nmotor-time-constant-up = 0.072\n"
         "motor-time-constant-down = 0.072\nrotor-drag-coefficient = 1.02506e-06\n"
         "rolling-moment-coefficient = 0\nrotor-height = 0\n";
  const CommandResult r = run_quadtune(
      "tune --plant-file " + (dir / "weak.ini").string() +
      " --hold 1 --waypoints '0,0,0,0; 1,0,0,0.3' --free kp --budget 24 --scenarios 3 "
      "--validation-plants 2 --validation-trajectories 1 --validation-wide-plants 1 --out " +
      (dir / "run").string());
  ASSERT_EQ(r.exit_code, 0) << r.out;
  EXPECT_EQ(r.out.find("better than the published set"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("validation: no verdict: neither the tuned nor the published gains fly "
                       "any of the 4 held-out case(s); how the flights ended: tuned "),
            std::string::npos)
      << r.out;
  const std::string summary = read_file_bytes(dir / "run" / "summary.json");
  EXPECT_NE(summary.find("\"verdict\":\"none_flown\""), std::string::npos) << summary;
  EXPECT_NE(summary.find("\"flown_best\":0,\"flown_published\":0"), std::string::npos) << summary;
  fs::remove_all(dir);
}

}  // namespace
