#include "tuner/cost.h"

#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "tuner/evaluator.h"

namespace quadtune {
namespace {

RolloutResult ok_flight(double rms, double yaw, double saturation, double chattering) {
  RolloutResult r;
  r.flight_duration_s = 70.0;
  r.metrics.flown_time_s = 70.0;
  r.metrics.rms_position_error_m = rms;
  r.metrics.rms_yaw_error_rad = yaw;
  r.metrics.saturation_fraction = saturation;
  r.metrics.chattering_rad_s2 = chattering;
  return r;
}

RolloutResult failed_at(double time_s) {
  RolloutResult r = ok_flight(0.01, 0.01, 0.0, 10.0);
  r.status = RolloutStatus::kDiverged;
  r.reason = FailureReason::kTilt;
  r.metrics.flown_time_s = time_s;
  return r;
}

TEST(Cost, TermsAreWeightsTimesMetricsOverTheirScales) {
  const CostWeights w;  // Tracking 8, heading 1, saturation 4, chattering 1.
  const CostTerms t = cost_terms(ok_flight(0.08, 0.05, 0.15, 2e4), w);
  EXPECT_DOUBLE_EQ(t.tracking, 8.0);
  EXPECT_DOUBLE_EQ(t.heading, 1.0);
  EXPECT_DOUBLE_EQ(t.saturation, 4.0);
  EXPECT_DOUBLE_EQ(t.chattering, 1.0);
  EXPECT_EQ(t.failure, 0.0);
  EXPECT_DOUBLE_EQ(t.total(), 14.0);
  CostWeights heavy = w;
  heavy.chattering = 3.0;
  EXPECT_DOUBLE_EQ(cost_terms(ok_flight(0.08, 0.05, 0.15, 2e4), heavy).chattering, 3.0);
}

TEST(Cost, EveryFailureCostsMoreThanAnyFinishedFlight) {
  const CostWeights w;
  const double worst_ok = cost_terms(ok_flight(1e9, 1e9, 1.0, 1e12), w).total();
  EXPECT_LE(worst_ok, performance_cap(w));
  const double late_failure = cost_terms(failed_at(69.9), w).total();
  EXPECT_GT(late_failure, worst_ok);
  EXPECT_GT(late_failure, max_flown_cost(w));
}

TEST(Cost, TheMostAFlightWithinTheConstraintsCostsIsEveryCappedTermAtTheCap) {
  // The bound is what cost_terms gives the worst such flight, not a number of its own.
  CostWeights heavy;
  heavy.tracking = heavy.heading = heavy.saturation = heavy.chattering = 1e6;
  heavy.saturation_scale = 1e-3;  // So that full saturation reaches the cap too.
  heavy.constraint_base = 1e9;
  heavy.failure_base = 1e10;
  heavy.nominal_saturation_limit = 1.0;  // One flight's terms; the budget is judge()'s.
  EXPECT_DOUBLE_EQ(cost_terms(ok_flight(1e9, 1e9, 1.0, 1e12), heavy).total(),
                   performance_cap(heavy));
  EXPECT_EQ(performance_cap(heavy), kTermCap * 4e6);
  // With the nominal budget in force its price joins the bound.
  heavy.nominal_saturation_limit = 0.165;
  EXPECT_EQ(performance_cap(heavy), kTermCap * (4e6 + heavy.nominal_saturation_excess));
  // total() is the capped terms, then the penalties, bit for bit in declaration order.
  const CostTerms t{0.1, 0.2, 0.3, 0.4, 120.25, 1000.5};
  EXPECT_EQ(t.total(), ((0.1 + 0.2 + 0.3 + 0.4) + 120.25) + 1000.5);
}

TEST(Cost, ValidationRejectsAFailureBaseBelowTheMostAFlownFlightCosts) {
  // With base 0 a failed flight could cost less than a finished one (2.97 against 4.18).
  CostWeights w;
  w.failure_base = 0.0;
  w.failure_per_unflown = 0.0;
  try {
    validate(w);
    FAIL() << "failure-base 0 accepted";
  } catch (const std::invalid_argument& e) {
    const std::string message = e.what();
    // 14 weights' worth of metrics and the nominal budget's 40 at 100 scales, the constraint
    // base 1e5 and three violations of up to 1e5.
    EXPECT_NE(message.find("failure-base = 0: must be at least 505400"), std::string::npos)
        << message;
    EXPECT_NE(message.find("never costs less than a flown one"), std::string::npos) << message;
  }
  w.failure_base = std::nextafter(max_flown_cost(w), 0.0);
  EXPECT_THROW(validate(w), std::invalid_argument);
  // At the bound a failure that flew almost everything still ranks below every flown flight.
  w.failure_base = max_flown_cost(w);
  EXPECT_NO_THROW(validate(w));
  RolloutResult worst_flown = ok_flight(1e9, 1e9, 1.0, 1e12);
  worst_flown.metrics.commanded_tilt_over_limit_fraction = 1.0;
  worst_flown.metrics.commanded_tilt_over_peak_fraction = 1.0;
  EXPECT_GE(cost_terms(failed_at(69.999), w).total(), cost_terms(worst_flown, w).total());
}

TEST(Cost, FailuresRankByHowFarTheyGot) {
  const CostWeights w;
  const double early = cost_terms(failed_at(1.0), w).total();
  const double middle = cost_terms(failed_at(30.0), w).total();
  const double late = cost_terms(failed_at(65.0), w).total();
  EXPECT_GT(early, middle);
  EXPECT_GT(middle, late);
}

TEST(Cost, ConstraintsRankEveryViolationBelowEveryFlightWithinThem) {
  const CostWeights w;
  const double worst_ok = cost_terms(ok_flight(1e9, 1e9, 1.0, 1e12), w).total();
  RolloutResult barely = ok_flight(0.001, 0.001, 0.0, 1.0);
  barely.metrics.commanded_tilt_over_peak_fraction = 1e-5;  // One step in 100,000 above the peak.
  const CostTerms t = cost_terms(barely, w);
  EXPECT_DOUBLE_EQ(t.constraint, w.constraint_base + w.constraint_per_violation * 1e-5);
  // Above the limit in 0.5 % of the steps is allowed (the 99th percentile is within it);
  // beyond, the excess is graded as a share of what is left.
  RolloutResult allowed = ok_flight(0.001, 0.001, 0.0, 1.0);
  allowed.metrics.commanded_tilt_over_limit_fraction = kCommandedTiltAllowance;
  EXPECT_EQ(cost_terms(allowed, w).constraint, 0.0);
  allowed.metrics.commanded_tilt_over_limit_fraction = 0.505;
  EXPECT_DOUBLE_EQ(cost_terms(allowed, w).constraint,
                   w.constraint_base + w.constraint_per_violation * 0.5 / 0.995);
  EXPECT_GT(t.total(), worst_ok);
  // The heading limit is a constraint of the same kind: 0.5 % of the steps allowed, graded.
  RolloutResult heading = ok_flight(0.05, 0.05, 0.1, 100.0);
  heading.metrics.yaw_error_over_limit_fraction = 0.004;
  EXPECT_EQ(cost_terms(heading, w).constraint, 0.0);
  heading.metrics.yaw_error_over_limit_fraction = 0.105;
  EXPECT_DOUBLE_EQ(cost_terms(heading, w).constraint,
                   w.constraint_base + w.constraint_per_violation * 0.1 / 0.995);
  // Graded: more of the flight above the limit costs more.
  RolloutResult more = barely;
  more.metrics.commanded_tilt_over_limit_fraction = 0.5;
  EXPECT_GT(cost_terms(more, w).total(), t.total());
  // The worst violation (every step over both tilt limits and the heading limit) is the most a
  // flown flight costs, and still below the latest failure.
  RolloutResult worst_violation = ok_flight(1e9, 1e9, 1.0, 1e12);
  worst_violation.metrics.commanded_tilt_over_limit_fraction = 1.0;
  worst_violation.metrics.commanded_tilt_over_peak_fraction = 1.0;
  worst_violation.metrics.yaw_error_over_limit_fraction = 1.0;
  CostWeights saturating = w;
  saturating.max_saturation_fraction = 0.0;
  saturating.nominal_saturation_limit = 0.0;
  saturating.saturation_scale = 0.01;  // So that full saturation reaches the term's cap.
  EXPECT_DOUBLE_EQ(
      judge(published_gains(), {&worst_violation, 1}, saturating, Aggregate::kMean, 1.0).cost,
      max_flown_cost(saturating));
  EXPECT_GT(cost_terms(failed_at(69.9), saturating).total(), max_flown_cost(saturating));
}

TEST(Cost, SaturationViolationIsTheShareAboveTheLimit) {
  CostWeights w;
  EXPECT_EQ(saturation_violation(0.3, w.max_saturation_fraction), 0.0);  // Default: no limit.
  // (0.3 - 0.2) / (1 - 0.2) of the way from the limit to every step saturated.
  EXPECT_DOUBLE_EQ(saturation_violation(0.3, 0.2), 0.1 / 0.8);
  EXPECT_EQ(saturation_violation(0.2, 0.2), 0.0);  // At the limit is within it.
  EXPECT_EQ(saturation_violation(std::nan(""), 0.2), 1.0);
  // cost_terms prices the tilt of one flight; the saturation is judged on a candidate's flights.
  EXPECT_EQ(cost_terms(ok_flight(0.05, 0.01, 0.3, 10.0), w).constraint, 0.0);
}

// The saturation limit bounds the mean over a candidate's flights: a heavy plant of a set may
// saturate more than the limit when the set as a whole does not.
TEST(Cost, JudgeAppliesTheSaturationLimitToTheMeanOfTheFlights) {
  CostWeights w;
  w.max_saturation_fraction = 0.25;
  const std::vector<RolloutResult> flights = {ok_flight(0.05, 0.01, 0.1, 10.0),
                                              ok_flight(0.05, 0.01, 0.3, 10.0)};
  const Gains g = published_gains();
  EXPECT_EQ(judge(g, flights, w, Aggregate::kMean, 1.0).terms.constraint, 0.0);
  EXPECT_EQ(judge(g, flights, w, Aggregate::kMean, 1.0).violating_flights, 0);
  w.max_saturation_fraction = 0.15;
  const Evaluation over = judge(g, flights, w, Aggregate::kMean, 1.0);
  EXPECT_DOUBLE_EQ(over.terms.constraint,
                   w.constraint_base + w.constraint_per_violation * (0.05 / 0.85));
  EXPECT_EQ(over.cost, over.terms.total());
  // One flight alone: its own saturation; the worst of the two: the heavier one's.
  EXPECT_EQ(judge(g, {&flights[0], 1}, w, Aggregate::kMean, 1.0).terms.constraint, 0.0);
  EXPECT_DOUBLE_EQ(judge(g, flights, w, Aggregate::kWorst, 1.0).terms.constraint,
                   w.constraint_base + w.constraint_per_violation * (0.15 / 0.85));
}

// The nominal budget prices scenario 0's saturation above its limit, and only scenario 0's: the
// other plants may saturate as they do. It is a performance term, not a constraint.
TEST(Cost, JudgePricesTheNominalSaturationAboveItsBudget) {
  CostWeights w;
  w.nominal_saturation_limit = 0.2;
  const Gains g = published_gains();
  const std::vector<RolloutResult> heavy_other = {ok_flight(0.05, 0.01, 0.1, 10.0),
                                                  ok_flight(0.05, 0.01, 0.9, 10.0)};
  const Evaluation within = judge(g, heavy_other, w, Aggregate::kMean, 1.0);
  EXPECT_EQ(within.nominal_excess, 0.0);
  const std::vector<RolloutResult> heavy_nominal = {heavy_other[1], heavy_other[0]};
  const Evaluation over = judge(g, heavy_nominal, w, Aggregate::kMean, 1.0);
  EXPECT_DOUBLE_EQ(over.nominal_excess, w.nominal_saturation_excess * 0.7 / w.saturation_scale);
  EXPECT_EQ(over.terms.saturation, within.terms.saturation);  // Outside the terms.
  EXPECT_EQ(over.terms.constraint, 0.0);
  EXPECT_EQ(over.cost, over.terms.total() + over.nominal_excess);
  EXPECT_GT(over.cost, within.cost);
  // At the limit is within it; a limit of 1 never binds.
  const std::vector<RolloutResult> at_limit = {ok_flight(0.05, 0.01, 0.2, 10.0)};
  EXPECT_EQ(judge(g, at_limit, w, Aggregate::kMean, 1.0).nominal_excess, 0.0);
  w.nominal_saturation_limit = 1.0;
  EXPECT_EQ(judge(g, heavy_nominal, w, Aggregate::kMean, 1.0).nominal_excess, 0.0);
  // A failed nominal flight is priced as a failure only.
  w.nominal_saturation_limit = 0.2;
  std::vector<RolloutResult> failed_nominal = heavy_nominal;
  failed_nominal[0] = failed_at(30.0);
  failed_nominal[0].metrics.saturation_fraction = 0.9;
  EXPECT_EQ(judge(g, failed_nominal, w, Aggregate::kMean, 1.0).nominal_excess, 0.0);
}

TEST(Cost, FailedFlightsCarryNoConstraintTerm) {
  RolloutResult r = failed_at(30.0);
  r.metrics.commanded_tilt_over_limit_fraction = 0.9;
  EXPECT_EQ(cost_terms(r, CostWeights{}).constraint, 0.0);
}

TEST(Cost, PenaltiesMustKeepTheRanking) {
  CostWeights w;
  w.constraint_base = performance_cap(w) - 1;
  EXPECT_THROW(validate(w), std::invalid_argument);
  w = CostWeights{};
  w.failure_base = max_flown_cost(w) - 1;
  try {
    validate(w);
    ADD_FAILURE() << "a failure base below a flown flight's cost was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("failure-base"), std::string::npos) << e.what();
  }
  w = CostWeights{};
  w.max_saturation_fraction = 1.5;
  EXPECT_THROW(validate(w), std::invalid_argument);
  w = CostWeights{};
  w.nominal_saturation_limit = -0.1;
  EXPECT_THROW(validate(w), std::invalid_argument);
}

TEST(Cost, NothingNonFiniteSurvives) {
  const CostWeights w;
  RolloutResult r = failed_at(10.0);
  r.status = RolloutStatus::kNonFinite;
  r.metrics.rms_position_error_m = NAN;
  r.metrics.chattering_rad_s2 = INFINITY;
  r.metrics.rms_yaw_error_rad = -NAN;
  const CostTerms t = cost_terms(r, w);
  EXPECT_TRUE(std::isfinite(t.total()));
  EXPECT_EQ(t.tracking, w.tracking * kTermCap);
  EXPECT_EQ(t.chattering, w.chattering * kTermCap);
  r.flight_duration_s = 0.0;
  EXPECT_TRUE(std::isfinite(cost_terms(r, w).total()));
}

TEST(Cost, ValidationNamesTheWeight) {
  CostWeights w;
  EXPECT_NO_THROW(validate(w));
  w.chattering_scale_rad_s2 = 0.0;
  try {
    validate(w);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("chattering-scale"), std::string::npos);
  }
  w = {};
  w.tracking = -1.0;
  EXPECT_THROW(validate(w), std::invalid_argument);
}

}  // namespace
}  // namespace quadtune
