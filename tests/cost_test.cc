#include "tuner/cost.h"

#include <cmath>
#include <string>

#include <gtest/gtest.h>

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

TEST(Cost, TermsAreMetricsOverTheirScales) {
  const CostWeights w;
  const CostTerms t = cost_terms(ok_flight(0.08, 0.05, 0.15, 2e4), w);
  EXPECT_DOUBLE_EQ(t.tracking, 1.0);
  EXPECT_DOUBLE_EQ(t.heading, 1.0);
  EXPECT_DOUBLE_EQ(t.saturation, 1.0);
  EXPECT_DOUBLE_EQ(t.chattering, 1.0);
  EXPECT_EQ(t.failure, 0.0);
  EXPECT_DOUBLE_EQ(t.total(), 4.0);
  CostWeights heavy = w;
  heavy.chattering = 3.0;
  EXPECT_DOUBLE_EQ(cost_terms(ok_flight(0.08, 0.05, 0.15, 2e4), heavy).chattering, 3.0);
}

TEST(Cost, EveryFailureCostsMoreThanAnyFinishedFlight) {
  const CostWeights w;
  const double worst_ok = cost_terms(ok_flight(1e9, 1e9, 1.0, 1e12), w).total();
  EXPECT_LE(worst_ok, kMaxFinishedFlightCost);
  const double late_failure = cost_terms(failed_at(69.9), w).total();
  EXPECT_GT(late_failure, worst_ok);
}

TEST(Cost, TheMostAFinishedFlightCostsIsEveryCappedTermAtTheCap) {
  // The bound is what cost_terms gives the worst finished flight, not a number of its own.
  CostWeights heavy;
  heavy.tracking = heavy.heading = heavy.saturation = heavy.chattering = 1e6;
  EXPECT_EQ(cost_terms(ok_flight(1e9, 1e9, 1.0, 1e12), heavy).total(), kMaxFinishedFlightCost);
  EXPECT_EQ(kMaxFinishedFlightCost,
            kTermCap * static_cast<double>(CostTerms{}.capped_terms().size()));
  // total() is the capped terms plus failure, bit for bit the sum in declaration order.
  const CostTerms t{0.1, 0.2, 0.3, 0.4, 100.5};
  EXPECT_EQ(t.total(), 0.1 + 0.2 + 0.3 + 0.4 + 100.5);
}

TEST(Cost, ValidationRejectsAFailureBaseBelowTheMostAFinishedFlightCosts) {
  // With base 0 a failed flight could cost less than a finished one (2.97 against 4.18).
  CostWeights w;
  w.failure_base = 0.0;
  w.failure_per_unflown = 0.0;
  try {
    validate(w);
    FAIL() << "failure-base 0 accepted";
  } catch (const std::invalid_argument& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find("failure-base = 0: must be >= 80"), std::string::npos) << message;
    EXPECT_NE(message.find("4 terms capped at 20"), std::string::npos) << message;
    EXPECT_NE(message.find("every failed flight costs more"), std::string::npos) << message;
  }
  w.failure_base = std::nextafter(kMaxFinishedFlightCost, 0.0);
  EXPECT_THROW(validate(w), std::invalid_argument);
  // At the bound a failure that flew almost everything still ranks below every finished flight.
  w.failure_base = kMaxFinishedFlightCost;
  EXPECT_NO_THROW(validate(w));
  EXPECT_GE(cost_terms(failed_at(69.999), w).total(),
            cost_terms(ok_flight(1e9, 1e9, 1.0, 1e12), w).total());
}

TEST(Cost, FailuresRankByHowFarTheyGot) {
  const CostWeights w;
  const double early = cost_terms(failed_at(1.0), w).total();
  const double middle = cost_terms(failed_at(30.0), w).total();
  const double late = cost_terms(failed_at(65.0), w).total();
  EXPECT_GT(early, middle);
  EXPECT_GT(middle, late);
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
  EXPECT_EQ(t.tracking, kTermCap);
  EXPECT_EQ(t.chattering, kTermCap);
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
