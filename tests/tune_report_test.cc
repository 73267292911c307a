// The report a tune ends with (apps/quadtune/tune_report.h): its tables name the plant and the reference
// flown, and keep their columns apart whatever the figures.
#include "apps/quadtune/tune_report.h"

#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

namespace quadtune {
namespace {

// A validation of one scenario, the nominal plant, with these metrics for the best and the
// published set.
Validation nominal_only(const Metrics& best, const Metrics& published) {
  Validation v;
  v.scenarios = 1;
  v.rows.resize(2);
  v.rows[0].metrics = best;
  v.rows[1].metrics = published;
  return v;
}

std::vector<std::string> lines_of(const std::string& text) {
  std::stringstream in(text);
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

TEST(TuneReport, TheNominalTableNamesThePlantAndTheReferenceFlown) {
  Evaluation best, published;
  const Validation v = nominal_only(best.metrics, published.metrics);
  const std::string report =
      tune_report(best, published, 1, &v, "crazyflie flying circle:radius=0.5");
  EXPECT_NE(report.find("the nominal plant, crazyflie flying circle:radius=0.5:\n"),
            std::string::npos)
      << report;
  EXPECT_EQ(report.find("as the seed flew it"), std::string::npos) << report;
}

// The held-out cases are the verdict's: no table of their own, and none titled as a nominal one.
TEST(TuneReport, OnlyTheNominalFlightsHaveTablesOfTheirOwn) {
  Evaluation best, published;
  Validation v = nominal_only(best.metrics, published.metrics);
  v.scenarios = 3;
  v.rows.resize(6);
  v.rows[1].scenario_kind = v.rows[4].scenario_kind = ScenarioKind::kHeldOutTrajectory;
  v.rows[2].scenario_kind = v.rows[5].scenario_kind = ScenarioKind::kWidePlant;
  v.rows[3] = v.rows[0];
  v.rows[0].scenario_kind = v.rows[3].scenario_kind = ScenarioKind::kNominal;
  const std::string report = tune_report(best, published, 1, &v, "crazys flying handout");
  EXPECT_NE(report.find("the nominal plant, crazys flying handout:\n"), std::string::npos);
  EXPECT_EQ(report.find("the nominal plant", report.find("the nominal plant") + 1),
            std::string::npos)
      << report;
}

// Tracking errors of hundreds of millimetres on every axis (a fast waypoint course): each
// figure stays a column of its own, two spaces at least from the one before.
TEST(TuneReport, WideFiguresKeepTheirColumnsApart) {
  Evaluation best, published;
  best.metrics.rms_axis_error_m = {0.4544, 0.4286, 0.6539};
  published.metrics.rms_axis_error_m = {0.5396, 0.2780, 0.0518};
  best.metrics.chattering_rad_s2 = 1.234567e7;
  const Validation v = nominal_only(best.metrics, published.metrics);
  const std::string report = tune_report(best, published, 3, &v, "crazys flying handout");
  int tables = 0;
  for (const std::string& line : lines_of(report)) {
    if (line.rfind("    x / y / z", 0) != 0) continue;
    ++tables;
    EXPECT_NE(line.find("  454.4/428.6/653.9  539.6/278.0/51.8"), std::string::npos) << line;
  }
  EXPECT_EQ(tables, 2) << report;  // The nominal plant's table and the training plants'.
  // Every row of a table has the same length: the columns line up.
  std::size_t width = 0;
  for (const std::string& line : lines_of(report)) {
    if (line.rfind("  ", 0) != 0) {
      width = 0;  // A table's title.
      continue;
    }
    if (width == 0) width = line.size();
    EXPECT_EQ(line.size(), width) << line << "\n" << report;
  }
}

TEST(TuneReport, FiguresThatFitKeepTheSixteenCharacterColumns) {
  Evaluation best, published;
  best.metrics.rms_axis_error_m = {0.0213, 0.0192, 0.0104};
  const std::string report = tune_report(best, published, 1, nullptr, "crazys flying handout");
  EXPECT_NE(report.find("    x / y / z                 21.3/19.2/10.4     0.0/0.0/0.0\n"),
            std::string::npos)
      << report;
}

}  // namespace
}  // namespace quadtune
