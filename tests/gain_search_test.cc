// The trade-off search over the gains (pareto/gain_search.h run_gain_search) and its front
// (pareto/gain_front.h): the start gains come first, every record is tagged with the generation
// that bred it and reaches the sink before the observer hears of that generation's end, a stop
// request ends the search between generations, and the front holds exactly the non-dominated
// records.
#include "pareto/gain_search.h"

#include <gtest/gtest.h>

#include "pareto/gain_front.h"

namespace quadtune {
namespace {

SearchSpace full_space() {
  std::array<bool, kGainCount> free;
  free.fill(true);
  return SearchSpace(default_gain_bounds(), free, true, published_gains());
}

class GainSearch : public ::testing::Test {
 protected:
  GainSearch() { problem_.scenarios = {Scenario{}}; }  // The nominal CrazyS plant.
  TuningProblem problem_;
  const SearchSpace space_ = full_space();
  const std::vector<GainObjective> objectives_ = {GainObjective::kTracking,
                                                  GainObjective::kChattering};
};

TEST_F(GainSearch, StartsFromTheStartGainsAndTagsEachRecordWithItsGeneration) {
  Evaluator evaluator(problem_, 2);
  MooSettings settings;
  settings.population = 8;
  settings.generations = 2;
  std::vector<ParetoRecord> records;
  std::vector<long> seen_at_end;  // Records the sink had when each generation ended.
  const MooResult result = run_gain_search(
      evaluator, space_, objectives_, settings,
      [&](const std::vector<ParetoRecord>& batch) {
        records.insert(records.end(), batch.begin(), batch.end());
      },
      [&](int done, const MooResult& now) {
        EXPECT_EQ(now.evaluations, static_cast<long>(records.size()));
        seen_at_end.push_back(static_cast<long>(records.size()));
        EXPECT_EQ(done, static_cast<int>(seen_at_end.size()) - 1);
      });
  EXPECT_FALSE(result.stopped_early);
  ASSERT_EQ(records.size(), 24u);
  EXPECT_EQ(seen_at_end, (std::vector<long>{8, 16, 24}));
  EXPECT_EQ(gain_values(records[0].point.evaluation.gains),
            gain_values(space_.to_gains(space_.start_coordinates())));
  for (std::size_t i = 0; i < records.size(); ++i) {
    EXPECT_EQ(records[i].point.index, static_cast<long>(i));
    EXPECT_EQ(records[i].generation, static_cast<int>(i / 8)) << i;
  }

  // The front: no record dominates a member, and every other record is dominated by one or
  // equals one.
  FrontState front;
  front.add(records);
  const std::vector<const ParetoRecord*> members = front.front();
  ASSERT_FALSE(members.empty());
  for (const ParetoRecord& r : records) {
    bool member = false, covered = false;
    for (const ParetoRecord* m : members) {
      EXPECT_FALSE(dominates(r.point.fitness, m->point.fitness));
      member = member || m->point.index == r.point.index;
      covered = covered || dominates(m->point.fitness, r.point.fitness) ||
                m->point.fitness == r.point.fitness;
    }
    EXPECT_TRUE(member || covered) << r.point.index;
  }
  EXPECT_EQ(front.feasible + front.violating + front.failed, 24);
}

TEST_F(GainSearch, AStopRequestEndsTheSearchBetweenGenerations) {
  Evaluator evaluator(problem_, 1);
  MooSettings settings;
  settings.algorithm = "moead";
  settings.population = 4;
  settings.generations = 5;
  int ended = 0;
  settings.stop_requested = [&] { return ended >= 2; };  // After generation 1.
  long flown = 0;
  const MooResult result = run_gain_search(
      evaluator, space_, objectives_, settings,
      [&](const std::vector<ParetoRecord>& batch) { flown += static_cast<long>(batch.size()); },
      [&](int, const MooResult&) { ++ended; });
  EXPECT_TRUE(result.stopped_early);
  EXPECT_EQ(result.generations, 1);
  EXPECT_EQ(flown, 8);
  EXPECT_EQ(result.evaluations, 8);
}

}  // namespace
}  // namespace quadtune
