#include "tuner/nlopt_optimizer.h"

#include <algorithm>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "tuner/test_functions.h"

namespace quadtune {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// The stochastic algorithms: their point sequence must change with the seed.
const std::vector<std::string> kStochastic = {"crs2", "isres", "esch"};

// A sphere centred outside the box [-1, 1]^4 in its first coordinate, so that the bounds
// matter: the constrained minimiser is (1, 0.3, -0.5, 0.1) with cost 1.
const Eigen::Vector4d kCentre(2.0, 0.3, -0.5, 0.1);
const Box kBox{Eigen::VectorXd::Constant(4, -1.0), Eigen::VectorXd::Constant(4, 1.0)};
const Eigen::Vector4d kStart(-0.6, 0.8, 0.7, -0.9);

double shifted_sphere(const Eigen::VectorXd& x) { return (x - kCentre).squaredNorm(); }

struct Recorder {
  std::vector<Eigen::VectorXd> points;
  std::vector<double> costs;
  std::vector<std::size_t> batch_sizes;
  BatchObjective objective() {
    return [this](const std::vector<Eigen::VectorXd>& batch, std::vector<double>& out) {
      batch_sizes.push_back(batch.size());
      for (std::size_t i = 0; i < batch.size(); ++i) {
        out[i] = shifted_sphere(batch[i]);
        points.push_back(batch[i]);
        costs.push_back(out[i]);
      }
    };
  }
};

OptimizerSettings settings_with(long budget, std::uint64_t seed = 0) {
  OptimizerSettings settings;
  settings.max_evaluations = budget;
  settings.seed = seed;
  return settings;
}

class EveryNloptAlgorithm : public testing::TestWithParam<std::string> {};

TEST_P(EveryNloptAlgorithm, HonoursBudgetAndBoundsAndMakesProgress) {
  NloptOptimizer optimizer(GetParam());
  Recorder recorder;
  const OptimizerResult r =
      optimizer.minimize(recorder.objective(), kStart, kBox, settings_with(400));
  EXPECT_LE(r.evaluations, 400);
  EXPECT_EQ(r.evaluations, static_cast<long>(recorder.points.size()));
  for (std::size_t size : recorder.batch_sizes) EXPECT_EQ(size, 1u);
  for (const Eigen::VectorXd& x : recorder.points) {
    ASSERT_TRUE((x.array() >= kBox.lower.array()).all() && (x.array() <= kBox.upper.array()).all());
  }
  // NLopt itself stayed in the box: the wrapper's clamp never had to act.
  EXPECT_EQ(r.detail.find("clamped"), std::string::npos) << r.detail;
  // The best point is the best the objective saw, and it is well below the start's cost.
  const double best_seen = *std::min_element(recorder.costs.begin(), recorder.costs.end());
  EXPECT_EQ(r.best_cost, best_seen);
  EXPECT_EQ(r.best_cost, shifted_sphere(r.best_point));
  // Progress: the excess over the constrained minimum 1 at least quartered in 400 evaluations.
  // The local methods and DIRECT-L reach the minimum; ESCH, the slowest, gets to about 0.2.
  const double start_excess = shifted_sphere(kStart) - 1.0;
  EXPECT_LT(r.best_cost - 1.0, 0.25 * start_excess) << r.detail;
}

TEST_P(EveryNloptAlgorithm, UsesItsBudgetOrSaysTruthfullyWhyNot) {
  // The minimiser lies on a bound, so PRAXIS (whose out-of-bounds proposals NLopt counts toward
  // maxeval without evaluating them) would end short of the budget if nothing spent the rest.
  for (const long budget : {100L, 300L, 1000L}) {
    SCOPED_TRACE(testing::Message() << "budget " << budget);
    NloptOptimizer optimizer(GetParam());
    Recorder recorder;
    const OptimizerResult r =
        optimizer.minimize(recorder.objective(), kStart, kBox, settings_with(budget));
    EXPECT_EQ(r.evaluations, static_cast<long>(recorder.points.size()));
    if (r.stop_reason == StopReason::kBudget) {
      EXPECT_EQ(r.evaluations, budget) << r.detail;
    } else {
      // Short of the budget only by the algorithm's own convergence test, never by NLopt's count.
      EXPECT_EQ(r.stop_reason, StopReason::kConverged) << r.detail;
      EXPECT_LT(r.evaluations, budget);
      EXPECT_EQ(r.detail.find("MAXEVAL_REACHED"), std::string::npos) << r.detail;
    }
  }
}

// The detail is for a person: no NLopt enum (FORCED_STOP after every run its budget ended, or
// XTOL_REACHED), and a stop the budget forced adds nothing to the stop reason's "budget".
TEST_P(EveryNloptAlgorithm, SaysWhyItStoppedInWords) {
  for (const long budget : {30L, 2000L}) {
    NloptOptimizer optimizer(GetParam());
    Recorder recorder;
    const OptimizerResult r =
        optimizer.minimize(recorder.objective(), kStart, kBox, settings_with(budget));
    for (const char* code : {"FORCED_STOP", "_REACHED", "SUCCESS", "ROUNDOFF", "FAILURE"}) {
      EXPECT_EQ(r.detail.find(code), std::string::npos) << budget << ": " << r.detail;
    }
    if (r.stop_reason == StopReason::kConverged) {
      EXPECT_FALSE(r.detail.empty());
    }
    if (r.stop_reason == StopReason::kBudget && r.detail.empty()) {
      EXPECT_EQ(stop_description(r), "budget");
    }
  }
}

TEST(NloptOptimizer, PraxisSpendsTheBudgetItsOutOfBoundsProposalsTook) {
  Recorder recorder;
  const OptimizerResult r =
      NloptOptimizer("praxis").minimize(recorder.objective(), kStart, kBox, settings_with(300));
  EXPECT_EQ(r.stop_reason, StopReason::kBudget) << r.detail;
  EXPECT_EQ(recorder.points.size(), 300u);
  EXPECT_NE(r.detail.find("proposals outside the bounds counted by NLopt"), std::string::npos)
      << r.detail;
  EXPECT_NE(r.detail.find("restarted"), std::string::npos) << r.detail;
  // The restarts go on from the best point, so they do not lose ground: the excess over the
  // constrained minimum ends below the 0.0102 of the first 177 evaluations alone.
  EXPECT_LT(r.best_cost - 1.0, 1e-3);
}

TEST_P(EveryNloptAlgorithm, BudgetIsAHardCapEvenBelowTheInitialPopulation) {
  // 7 points is less than CRS2's, ISRES's and ESCH's initial population and less than BOBYQA's
  // 2n + 1 interpolation points: the wrapper has to cut NLopt off.
  NloptOptimizer optimizer(GetParam());
  Recorder recorder;
  const OptimizerResult r =
      optimizer.minimize(recorder.objective(), kStart, kBox, settings_with(7));
  EXPECT_EQ(r.stop_reason, StopReason::kBudget) << r.detail;
  EXPECT_LE(recorder.points.size(), 7u);
  EXPECT_EQ(r.evaluations, static_cast<long>(recorder.points.size()));
}

TEST_P(EveryNloptAlgorithm, ObjectiveExceptionIsRethrownAndTheBestPointKept) {
  struct Boom : std::runtime_error {
    Boom() : std::runtime_error("boom") {}
  };
  NloptOptimizer optimizer(GetParam());
  long calls = 0;
  double best_seen = kInf;
  const BatchObjective objective = [&](const std::vector<Eigen::VectorXd>& batch,
                                       std::vector<double>& costs) {
    if (++calls == 30) throw Boom();
    costs[0] = shifted_sphere(batch[0]);
    best_seen = std::min(best_seen, costs[0]);
  };
  OptimizerSettings settings = settings_with(1000);
  double best_reported = kInf;
  Eigen::VectorXd best_point;
  settings.on_new_best = [&](const Eigen::VectorXd& x, double cost, long evaluations) {
    EXPECT_LT(cost, best_reported);
    EXPECT_LE(evaluations, calls);
    best_reported = cost;
    best_point = x;
  };
  EXPECT_THROW(optimizer.minimize(objective, kStart, kBox, settings), Boom);
  EXPECT_EQ(calls, 30);  // Stopped at once: no call after the throw.
  EXPECT_EQ(best_reported, best_seen);
  EXPECT_EQ(shifted_sphere(best_point), best_seen);
  // The optimiser is usable again after the exception.
  Recorder recorder;
  EXPECT_NO_THROW(optimizer.minimize(recorder.objective(), kStart, kBox, settings_with(50)));
}

TEST_P(EveryNloptAlgorithm, SameSeedGivesTheSameSequenceOfPoints) {
  NloptOptimizer optimizer(GetParam());
  Recorder a, b;
  optimizer.minimize(a.objective(), kStart, kBox, settings_with(300, 11));
  // Another run in between, with another seed, must not leak into the next one.
  Recorder other;
  optimizer.minimize(other.objective(), kStart, kBox, settings_with(300, 12));
  optimizer.minimize(b.objective(), kStart, kBox, settings_with(300, 11));
  ASSERT_EQ(a.points.size(), b.points.size());
  for (std::size_t i = 0; i < a.points.size(); ++i) ASSERT_EQ(a.points[i], b.points[i]) << i;
  if (std::find(kStochastic.begin(), kStochastic.end(), GetParam()) != kStochastic.end()) {
    const std::size_t common = std::min(a.points.size(), other.points.size());
    bool differs = false;
    for (std::size_t i = 0; i < common; ++i) differs = differs || a.points[i] != other.points[i];
    EXPECT_TRUE(differs) << "the seed did not reach NLopt's generator";
  }
}

TEST_P(EveryNloptAlgorithm, StopRequestEndsTheRun) {
  NloptOptimizer optimizer(GetParam());
  Recorder recorder;
  OptimizerSettings settings = settings_with(1000);
  settings.stop_requested = [&recorder] { return recorder.points.size() >= 12; };
  const OptimizerResult r = optimizer.minimize(recorder.objective(), kStart, kBox, settings);
  EXPECT_EQ(r.stop_reason, StopReason::kStopRequested) << r.detail;
  EXPECT_EQ(r.evaluations, 12);
  EXPECT_EQ(r.best_cost, *std::min_element(recorder.costs.begin(), recorder.costs.end()));
}

INSTANTIATE_TEST_SUITE_P(NloptOptimizer, EveryNloptAlgorithm,
                         testing::ValuesIn(nlopt_optimizer_names()),
                         [](const testing::TestParamInfo<std::string>& info) {
                           std::string name = info.param;
                           std::replace(name.begin(), name.end(), '-', '_');
                           return name;
                         });

TEST(NloptOptimizer, ListsTheTenAlgorithms) {
  EXPECT_EQ(nlopt_optimizer_names(),
            (std::vector<std::string>{"bobyqa", "cobyla", "sbplx", "neldermead", "praxis", "crs2",
                                      "isres", "esch", "direct-l", "mlsl"}));
}

TEST(NloptOptimizer, StopsAtTheTarget) {
  // Interior minimiser 0 of the plain sphere; BOBYQA's quadratic model finds it quickly.
  NloptOptimizer bobyqa("bobyqa");
  OptimizerSettings settings = settings_with(1000);
  settings.target_value = 1e-12;
  long calls = 0;
  const BatchObjective objective = [&calls](const std::vector<Eigen::VectorXd>& batch,
                                            std::vector<double>& costs) {
    ++calls;
    costs[0] = sphere(batch[0]);
  };
  const OptimizerResult r = bobyqa.minimize(objective, kStart, kBox, settings);
  EXPECT_EQ(r.stop_reason, StopReason::kTarget);
  EXPECT_LE(r.best_cost, 1e-12);
  EXPECT_EQ(r.evaluations, calls);
  EXPECT_LT(calls, 100);
}

TEST(NloptOptimizer, MlslRunsSeveralLocalSearches) {
  // Rastrigin in 2-D has many basins; MLSL's local searches must leave the first one and find
  // a better minimum than one BOBYQA run from the same start.
  const Box box{Eigen::Vector2d(-5.12, -5.12), Eigen::Vector2d(5.12, 5.12)};
  const Eigen::Vector2d start(3.9, -4.1);
  OptimizerSettings settings = settings_with(3000);
  const BatchObjective f = batch_objective(TestFunction::kRastrigin);
  const OptimizerResult local = NloptOptimizer("bobyqa").minimize(f, start, box, settings);
  const OptimizerResult mlsl = NloptOptimizer("mlsl").minimize(f, start, box, settings);
  EXPECT_GT(local.best_cost, 0.5);  // BOBYQA ends in a local minimum (cost >= about 1)...
  EXPECT_LT(mlsl.best_cost, 1e-6) << mlsl.detail;  // ... MLSL finds the global one.
}

TEST(NloptOptimizer, RejectsUnknownNamesAndBadOptions) {
  EXPECT_THROW(NloptOptimizer("newuoa"), std::invalid_argument);
  NloptOptions options;
  options.local_algorithm = "direct-l";  // Global: not a local search.
  EXPECT_THROW(NloptOptimizer("mlsl", options), std::invalid_argument);
  options = {};
  options.relative_xtol = -1.0;
  EXPECT_THROW(NloptOptimizer("bobyqa", options), std::invalid_argument);
  Recorder recorder;
  EXPECT_THROW(NloptOptimizer("bobyqa").minimize(recorder.objective(), Eigen::Vector2d(0, 0), kBox,
                                                 settings_with(10)),
               std::invalid_argument);
  EXPECT_TRUE(recorder.points.empty());
}

TEST(NloptOptimizer, LocalToleranceOptionsTakeEffect) {
  // With a loose top-level tolerance BOBYQA ends by itself (kConverged) well before the budget.
  NloptOptions options;
  options.relative_ftol = 1e-3;
  Recorder recorder;
  const OptimizerResult r = NloptOptimizer("bobyqa", options)
                                .minimize(recorder.objective(), kStart, kBox, settings_with(5000));
  EXPECT_EQ(r.stop_reason, StopReason::kConverged) << r.detail;
  EXPECT_LT(r.evaluations, 5000);
}

}  // namespace
}  // namespace quadtune
