// quadtune pareto through the binary: the front against every evaluation, determinism across
// thread counts, interrupt and resume, the pick rules, and bad input.
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "tests/run_quadtune.h"

namespace quadtune {
namespace {

namespace fs = std::filesystem;
using testing::CommandResult;
using testing::read_file_bytes;
using testing::run_quadtune;

// A small run: two training plants, 8 individuals, 3 generations (32 evaluations, 64 rollouts) of a
// 7 s flight.
constexpr const char* kSmallRun =
    "pareto --scenarios 2 --population 8 --generations 3 --validation-plants 1 "
    "--waypoints '0,0,0,0; 3,0,0,1; 6,0.5,0.5,1' --hold 1";

struct Table {
  std::vector<std::string> columns;
  std::vector<std::vector<std::string>> rows;
  int column(const std::string& name) const {
    const auto it = std::find(columns.begin(), columns.end(), name);
    return it == columns.end() ? -1 : static_cast<int>(it - columns.begin());
  }
  std::vector<double> numbers(std::size_t row, const std::string& prefix) const {
    std::vector<double> out;
    for (std::size_t c = 0; c < columns.size(); ++c) {
      if (columns[c].rfind(prefix, 0) == 0) out.push_back(std::stod(rows[row][c]));
    }
    return out;
  }
};

Table read_table(const fs::path& path) {
  std::stringstream in(read_file_bytes(path));
  Table t;
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("#", 0) == 0) continue;
    std::vector<std::string> fields;
    std::stringstream row(line);
    for (std::string f; std::getline(row, f, ',');) fields.push_back(f);
    if (!line.empty() && line.back() == ',') fields.emplace_back();
    if (t.columns.empty()) {
      t.columns = fields;
    } else {
      t.rows.push_back(fields);
    }
  }
  return t;
}

bool dominates(const std::vector<double>& a, const std::vector<double>& b) {
  bool better = false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (a[i] > b[i]) return false;
    better = better || a[i] < b[i];
  }
  return better;
}

class Pareto : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() / (std::string("quadtune_pareto_") + info->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  // Without the picture unless asked for (matplotlib takes a few seconds to start).
  CommandResult pareto(const std::string& args, const std::string& out, bool plot = false) {
    return run_quadtune(std::string(kSmallRun) + " " + args + " --out '" + (dir_ / out).string() +
                        "' --plot=" + (plot ? "true" : "false"));
  }
  fs::path dir_;
};

TEST_F(Pareto, NoFrontRowIsDominatedByAnyEvaluationAndEveryOtherIsDominated) {
  const CommandResult r = pareto("--mark public_95_6", "run");
  ASSERT_EQ(r.exit_code, 0) << r.out;
  const Table front = read_table(dir_ / "run/front.csv");
  const Table all = read_table(dir_ / "run/all.csv");
  ASSERT_EQ(all.rows.size(), 32u);
  ASSERT_GE(front.rows.size(), 2u) << r.out;
  const int feasibility = all.column("feasibility");
  bool any_feasible = false;
  for (const auto& row : all.rows) any_feasible = any_feasible || row[feasibility] == "feasible";
  ASSERT_TRUE(any_feasible);
  std::vector<std::string> front_index;
  for (std::size_t f = 0; f < front.rows.size(); ++f) {
    EXPECT_EQ(front.rows[f][feasibility], "feasible");
    front_index.push_back(front.rows[f][0]);
    const std::vector<double> mine = front.numbers(f, "fitness_");
    ASSERT_EQ(mine.size(), 4u);  // tracking, heading, chattering, saturation by default.
    for (std::size_t a = 0; a < all.rows.size(); ++a) {
      EXPECT_FALSE(dominates(all.numbers(a, "fitness_"), mine))
          << "all.csv row " << a << " dominates front row " << front.rows[f][0];
    }
    // Its validation figures are there once the run is complete.
    EXPECT_NE(front.rows[f][front.column("validation_rms_median_m")], "");
  }
  // And the front is the whole non-dominated set: each other row is dominated by a front row or
  // equals one.
  for (std::size_t a = 0; a < all.rows.size(); ++a) {
    if (std::find(front_index.begin(), front_index.end(), all.rows[a][0]) != front_index.end()) {
      continue;
    }
    const std::vector<double> theirs = all.numbers(a, "fitness_");
    bool covered = false;
    for (std::size_t f = 0; f < front.rows.size(); ++f) {
      const std::vector<double> mine = front.numbers(f, "fitness_");
      covered = covered || dominates(mine, theirs) || mine == theirs;
    }
    EXPECT_TRUE(covered) << "all.csv row " << a << " is on no front";
  }
  // Violating and failing rows carry the penalty in every objective, above every feasible one.
  for (std::size_t a = 0; a < all.rows.size(); ++a) {
    const std::vector<double> f = all.numbers(a, "fitness_");
    if (all.rows[a][feasibility] == "feasible") {
      for (const double v : f) EXPECT_LE(v, 100.0);
    } else {
      for (const double v : f) EXPECT_EQ(v, f[0]);
      EXPECT_GE(f[0], 1e5);
    }
  }
  const std::string summary = read_file_bytes(dir_ / "run/summary.json");
  EXPECT_NE(summary.find("\"objectives\": {\"tracking\":\"rms_position_error_m\","
                         "\"heading\":\"rms_yaw_error_rad\",\"chattering\":\"chattering\","
                         "\"saturation\":\"saturation_fraction\"}"),
            std::string::npos)
      << summary;
  EXPECT_NE(summary.find("\"rollouts\": 64"), std::string::npos) << summary;
  EXPECT_NE(summary.find("\"reference_scales\""), std::string::npos) << summary;
  EXPECT_NE(summary.find("\"marks\": {\"public_95_6\":{\"objectives\":{\"tracking\":"),
            std::string::npos)
      << summary;
  // knee.ini re-flies with simulate.
  const CommandResult refly =
      run_quadtune("simulate --config '" + (dir_ / "run/scenario.ini").string() + "' --gains '" +
                   (dir_ / "run/knee.ini").string() + "'");
  EXPECT_EQ(refly.exit_code, 0) << refly.out;
}

TEST_F(Pareto, OneAndTwoThreadsGiveTheSameFront) {
  ASSERT_EQ(pareto("--threads 1", "one").exit_code, 0);
  ASSERT_EQ(pareto("--threads 2", "two").exit_code, 0);
  for (const char* file : {"front.csv", "all.csv", "knee.ini", "config.ini", "scenario.ini"}) {
    const std::string one = read_file_bytes(dir_ / "one" / file);
    EXPECT_FALSE(one.empty()) << file;
    EXPECT_EQ(one, read_file_bytes(dir_ / "two" / file)) << file;
  }
}

TEST_F(Pareto, AnInterruptedRunResumesToTheFilesOfTheUninterruptedRun) {
  for (const char* algo : {"nsga2", "moead", "weighted-cmaes"}) {
    const std::string a = std::string("--algo ") + algo;
    ASSERT_EQ(pareto(a, std::string("ref_") + algo).exit_code, 0);
    const std::string run = (dir_ / (std::string("run_") + algo)).string();
    const CommandResult stopped =
        pareto(a + " --checkpoint-seconds 0 --test-interrupt-after 13", std::string("run_") + algo);
    ASSERT_EQ(stopped.exit_code, 130) << stopped.out;
    EXPECT_NE(read_file_bytes(run + "/summary.json").find("\"status\": \"interrupted\""),
              std::string::npos);
    // Without --plot: the run's own --plot false holds, so no front.png appears.
    const CommandResult resumed = run_quadtune("pareto --resume '" + run + "' --threads 1");
    ASSERT_EQ(resumed.exit_code, 0) << resumed.out;
    auto files = [](const fs::path& folder) {
      std::vector<std::string> names;
      for (const auto& entry : fs::directory_iterator(folder)) {
        names.push_back(entry.path().filename().string());
      }
      std::sort(names.begin(), names.end());
      return names;
    };
    EXPECT_EQ(files(run), files(dir_ / (std::string("ref_") + algo))) << algo;
    for (const char* file : {"front.csv", "all.csv", "knee.ini", "config.ini"}) {
      EXPECT_EQ(read_file_bytes(run + "/" + file),
                read_file_bytes(dir_ / (std::string("ref_") + algo) / file))
          << algo << " " << file;
    }
    // summary.json too (its hypervolume after each generation included), but for the wall time
    // and the thread count.
    auto summary = [](const std::string& text) {
      std::stringstream in(text);
      std::string kept;
      for (std::string line; std::getline(in, line);) {
        if (line.find("\"wall_time_s\"") == std::string::npos &&
            line.find("\"threads\"") == std::string::npos) {
          kept += line + "\n";
        }
      }
      return kept;
    };
    const std::string resumed_summary = summary(read_file_bytes(run + "/summary.json"));
    EXPECT_NE(resumed_summary.find("\"by_generation\""), std::string::npos) << resumed_summary;
    EXPECT_EQ(resumed_summary,
              summary(read_file_bytes(dir_ / (std::string("ref_") + algo) / "summary.json")))
        << algo;
  }
}

// A law's own gains are searched values like the 14: an all.csv with one of them edited does not
// resume.
TEST_F(Pareto, AnEditedGainOfTheLawsOwnDoesNotResume) {
  const std::string run = (dir_ / "edited").string();
  ASSERT_EQ(pareto("--controller super-twisting --test-interrupt-after 13", "edited").exit_code,
            130);
  const std::string edited =
      quadtune::testing::with_field(read_file_bytes(run + "/all.csv"), 5, "gain_alpha1", "0.5");
  std::ofstream(run + "/all.csv", std::ios::trunc) << edited;
  const CommandResult r = run_quadtune("pareto --resume '" + run + "' --plot=false");
  EXPECT_EQ(r.exit_code, 1) << r.out;
  EXPECT_NE(r.out.find("evaluation 5: the search asked for another point than the log holds"),
            std::string::npos)
      << r.out;
}

// A front of four points with known figures: the rules must choose the row they say.
TEST_F(Pareto, PickRulesChooseThePointTheySay) {
  fs::create_directories(dir_ / "front");
  std::string csv =
      "# a front written by hand\n"
      "index,feasibility,fitness_tracking,fitness_chattering,rms_position_error_m,"
      "saturation_fraction,chattering,gain_kp,gain_kd,gain_k1,gain_k2,gain_k3,gain_k4,"
      "gain_lambda1,gain_lambda2,gain_lambda3,gain_lambda4,gain_b1,gain_b2,gain_b3,gain_b4\n";
  // index, tracking (m), chattering; saturation; kp marks the row.
  const char* rows[] = {"0,feasible,0.2,10,0.016,0.30,2e5,1,1,1,1,1,1,1,1,1,1,1,1,1,1",
                        "1,feasible,0.4,2,0.032,0.10,4e4,2,1,1,1,1,1,1,1,1,1,1,1,1,1",
                        "2,feasible,0.5,1,0.040,0.05,2e4,3,1,1,1,1,1,1,1,1,1,1,1,1,1",
                        "3,feasible,2.0,0.5,0.160,0.00,1e4,4,1,1,1,1,1,1,1,1,1,1,1,1,1"};
  for (const char* row : rows) csv += std::string(row) + "\n";
  std::ofstream(dir_ / "front/front.csv") << csv;
  auto picked_kp = [&](const std::string& rules) {
    const std::string out = (dir_ / "picked.ini").string();
    fs::remove(out);
    const CommandResult r = run_quadtune("pareto --pick '" + (dir_ / "front").string() + "' " +
                                         rules + " --out '" + out + "'");
    EXPECT_EQ(r.exit_code, 0) << rules << ": " << r.out;
    const std::string gains = read_file_bytes(out);
    const auto at = gains.find("kp = ");
    return at == std::string::npos ? -1.0 : std::stod(gains.substr(at + 5));
  };
  // Scaled over the four points, (0.2, 10) .. (2, 0.5): row 1 is at (0.11, 0.16), row 2 at
  // (0.17, 0.05), nearest the ideal point.
  EXPECT_EQ(picked_kp(""), 3.0);
  EXPECT_EQ(picked_kp("--max-rms 0.03"), 1.0);  // Row 0 alone is within 30 mm.
  // Rows 0 and 1: each is an end of the two, at distance 1; the tie goes to the lower index.
  EXPECT_EQ(picked_kp("--max-rms 0.035"), 1.0);
  EXPECT_EQ(picked_kp("--max-rms 0.05 --prefer chattering"), 3.0);
  EXPECT_EQ(picked_kp("--max-chattering 3e4 --prefer tracking"), 3.0);
  EXPECT_EQ(picked_kp("--max-saturation 0.2 --prefer tracking"), 2.0);
  const CommandResult none =
      run_quadtune("pareto --pick '" + (dir_ / "front").string() + "' --max-rms 0.01 --out '" +
                   (dir_ / "x.ini").string() + "'");
  EXPECT_EQ(none.exit_code, 1) << none.out;
  EXPECT_NE(none.out.find("lowest RMS is 0.016"), std::string::npos) << none.out;
  EXPECT_FALSE(fs::exists(dir_ / "x.ini"));
}

// Every column the pick reads is checked when front.csv is read, and every value in it: a missing
// column, text, NaN or a value out of range is an error naming the file, the line and the column,
// and no gains file is written.
TEST_F(Pareto, PickChecksEveryColumnItReadsAndEveryValueThere) {
  const std::string header =
      "index,feasibility,fitness_tracking,rms_position_error_m,saturation_fraction,"
      "chattering,gain_kp,gain_kd,gain_k1,gain_k2,gain_k3,gain_k4,gain_lambda1,gain_lambda2,"
      "gain_lambda3,gain_lambda4,gain_b1,gain_b2,gain_b3,gain_b4";
  const std::string good = "0,feasible,0.2,0.016,0.30,2e5,1,1,1,1,1,1,1,1,1,1,1,1,1,1";
  // The good row with field `at` replaced.
  auto row = [&](std::size_t at, const std::string& value) {
    std::vector<std::string> fields;
    std::stringstream in(good);
    for (std::string f; std::getline(in, f, ',');) fields.push_back(f);
    fields.at(at) = value;
    std::string out;
    for (const std::string& f : fields) out += (out.empty() ? "" : ",") + f;
    return out;
  };
  const std::string front = (dir_ / "front").string(), csv = front + "/front.csv";
  struct Case {
    std::string header, first_row, second_row, rules, message;
  };
  const Case cases[] = {
      {header.substr(6), good.substr(2), good.substr(2), "", csv + ": no column 'index'"},
      {header, good, row(0, "1.5"), "",
       csv + " line 4, column 'index': '1.5': must be a whole number >= 0"},
      {header, good, row(7, "nan"), "",
       csv + " line 4, column 'gain_kd': 'nan': must be finite and >= 0"},
      {header, good, row(7, "-1"), "",
       csv + " line 4, column 'gain_kd': '-1': must be finite and >= 0"},
      {header, good, row(7, "fast"), "", csv + " line 4, column 'gain_kd': 'fast': not a number"},
      {header, row(16, "0"), good, "",
       csv + " line 3, column 'gain_b1': '0': must be finite and > 0"},
      {header, good, row(3, "-0.1"), "",
       "column 'rms_position_error_m': '-0.1': must be a number >= 0"},
      {header, good, row(5, "nan"), "", "column 'chattering': 'nan': must be a number >= 0"},
      {header, good, row(2, "nan"), "", "column 'fitness_tracking': 'nan': must be a number"},
      {header, good, good, "--prefer heading", csv + ": no column 'rms_yaw_error_rad'"},
      {header + ",gain_alpha1", good + ",1", good + ",1", "", csv + ": no column 'gain_alpha2'"},
  };
  fs::create_directories(front);
  const std::string out = (dir_ / "picked.ini").string();
  for (const Case& c : cases) {
    std::ofstream(csv, std::ios::trunc) << "# a front written by hand\n"
                                        << c.header << "\n"
                                        << c.first_row << "\n"
                                        << c.second_row << "\n";
    const CommandResult r =
        run_quadtune("pareto --pick '" + front + "' " + c.rules + " --out '" + out + "'");
    EXPECT_EQ(r.exit_code, 1) << c.message << ": " << r.out;
    EXPECT_NE(r.out.find(c.message), std::string::npos) << c.message << ": " << r.out;
    EXPECT_FALSE(fs::exists(out)) << c.message;
  }
  // The good rows pick.
  std::ofstream(csv, std::ios::trunc) << header << "\n" << good << "\n";
  EXPECT_EQ(run_quadtune("pareto --pick '" + front + "' --out '" + out + "'").exit_code, 0);
}

// front.png with Debian's matplotlib (skipped without it; the run itself never needs it).
TEST_F(Pareto, DrawsFrontPngWhereMatplotlibIsInstalled) {
  const bool matplotlib =
      std::system("/usr/bin/python3 -c 'import matplotlib' >/dev/null 2>&1") == 0;
  const CommandResult r = pareto("", "plot", true);
  ASSERT_EQ(r.exit_code, 0) << r.out;
  if (!matplotlib) {
    EXPECT_NE(r.out.find("front.png: skipped"), std::string::npos) << r.out;
    GTEST_SKIP() << "no matplotlib for /usr/bin/python3";
  }
  const std::string png = read_file_bytes(dir_ / "plot/front.png");
  ASSERT_GT(png.size(), 8u) << r.out;
  EXPECT_EQ(png.substr(1, 3), "PNG");
  for (const auto& entry : fs::directory_iterator(dir_ / "plot")) {
    EXPECT_EQ(entry.path().filename().string().find(".tmp-"), std::string::npos) << entry.path();
  }
}

TEST_F(Pareto, BadOptionsAreUsageErrorsNamingTheOption) {
  const std::pair<const char*, const char*> cases[] = {
      {"--population 10", "option 'population' = 10: must be a multiple of 4"},
      {"--objectives tracking", "option 'objectives' = 'tracking'"},
      {"--objectives tracking,speed", "'speed' is not an objective"},
      {"--hv-reference 1,2", "option 'hv-reference' = '1,2': 2 numbers for 4 objectives"},
      {"--algo nsga3", "option 'algo'"},
      {"--mark tuned=nothing.ini", "option 'mark' = 'tuned=nothing.ini'"},
  };
  for (const auto& [args, message] : cases) {
    const CommandResult r = run_quadtune(std::string("pareto --plot=false ") + args + " --out '" +
                                         (dir_ / "bad").string() + "'");
    EXPECT_EQ(r.exit_code, 2) << args << ": " << r.out;
    EXPECT_NE(r.out.find(message), std::string::npos) << args << ": " << r.out;
  }
  const CommandResult missing =
      run_quadtune("pareto --pick '" + (dir_ / "nothing").string() + "' --out x.ini");
  EXPECT_EQ(missing.exit_code, 2) << missing.out;
  EXPECT_NE(missing.out.find("no front.csv there"), std::string::npos) << missing.out;
}

}  // namespace
}  // namespace quadtune
