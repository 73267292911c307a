// The report a tune ends with (cli/tune_report.h): its tables name the plant and the reference
// flown.
#include "cli/tune_report.h"

#include <string>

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

}  // namespace
}  // namespace quadtune
