// The objectives of the trade-off search and its constraint handling (pareto/gain_objectives.h):
// every feasible candidate dominates every violating one, every violating one every failed one.
#include "pareto/gain_objectives.h"

#include <gtest/gtest.h>

#include "pareto/front.h"

namespace quadtune {
namespace {

Evaluation flown(double rms_m, double chattering, double saturation) {
  Evaluation e;
  e.metrics.rms_position_error_m = rms_m;
  e.metrics.chattering_rad_s2 = chattering;
  e.metrics.saturation_fraction = saturation;
  return e;
}

std::vector<double> fitness(const Evaluation& e) {
  const std::vector<GainObjective> o = {GainObjective::kTracking, GainObjective::kChattering,
                                        GainObjective::kSaturation};
  std::vector<double> values;
  for (const GainObjective x : o) values.push_back(objective_value(x, e, 0.0, 0.0));
  return penalised_fitness(o, values, e, CostWeights{});
}

TEST(GainObjectives, FeasibleDominatesViolatingDominatesFailedAndEachClassRanksByDegree) {
  const CostWeights w;
  // The worst feasible point: tracking and chattering at the cap, every rotor always clamped.
  const Evaluation worst_feasible = flown(1e3, 1e9, 1.0);
  Evaluation slightly_violating = flown(0.001, 1.0, 0.0);  // Better metrics than any feasible.
  slightly_violating.terms.constraint = w.constraint_base + 0.01 * w.constraint_per_violation;
  Evaluation more_violating = slightly_violating;
  more_violating.terms.constraint = w.constraint_base + 0.5 * w.constraint_per_violation;
  Evaluation failed_late = flown(0.001, 1.0, 0.0);
  failed_late.terms.failure = w.failure_base + 0.1 * w.failure_per_unflown;
  Evaluation failed_early = failed_late;
  failed_early.terms.failure = w.failure_base + 0.9 * w.failure_per_unflown;
  const std::vector<std::vector<double>> ranked = {
      fitness(flown(0.02, 2e4, 0.1)), fitness(worst_feasible), fitness(slightly_violating),
      fitness(more_violating),        fitness(failed_late),    fitness(failed_early)};
  EXPECT_EQ(fitness(worst_feasible), (std::vector<double>{kTermCap, kTermCap, 1.0 / 0.15}));
  for (std::size_t i = 1; i < ranked.size(); ++i) {
    for (std::size_t j = i + 1; j < ranked.size(); ++j) {
      EXPECT_TRUE(dominates(ranked[i], ranked[j])) << i << " over " << j;
    }
  }
  EXPECT_EQ(fitness(flown(0.04, 1e4, 0.075)), (std::vector<double>{0.5, 0.5, 0.5}));
}

TEST(GainObjectives, ListsAreCheckedAndRobustnessFiguresComeFromTheFlights) {
  EXPECT_EQ(objective_list_problem("tracking,chattering"), "");
  EXPECT_NE(objective_list_problem("tracking"), "");
  EXPECT_NE(objective_list_problem("tracking,tracking"), "");
  EXPECT_NE(objective_list_problem("tracking,"), "");
  EXPECT_NE(objective_list_problem("tracking,speed").find("'speed' is not an objective"),
            std::string::npos);
  std::vector<RolloutResult> flights(4);
  const double rms[] = {0.03, 0.01, 0.05, 0.02};
  for (int i = 0; i < 4; ++i) flights[i].metrics.rms_position_error_m = rms[i];
  EXPECT_EQ(worst_tracking(flights), 0.05);
  EXPECT_EQ(cvar_tracking(flights, 0.5), 0.04);  // The mean of the two largest.
  EXPECT_EQ(cvar_tracking(flights, 0.25), 0.05);
}

}  // namespace
}  // namespace quadtune
