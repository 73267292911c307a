// A long tune keeps its memory flat: after a warm-up run of N evaluations, a run of 10 N adds no
// more than a few megabytes to the peak resident set (getrusage ru_maxrss), for each kind of
// optimiser, with the history written and checkpointed as the CLI does; and the quadtune binary
// itself peaks at about the same resident set for 2,000 and 20,000 rollouts. Tiny flights keep
// it to seconds.
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <string>

#include <gtest/gtest.h>

#include "io/tune_outputs.h"
#include "tuner/evaluator.h"
#include "tuner/search_space.h"
#include "tuner/tune.h"

namespace quadtune {
namespace {

constexpr long kWarmUp = 2000;
constexpr long kLong = 20000;
// Generous: the history rows held between checkpoints and allocator slack, not growth per
// evaluation (20,000 evaluations of 400 bytes each would be 8 MB).
constexpr long kAllowedGrowthKb = 4 * 1024;

long peak_rss_kb() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return usage.ru_maxrss;  // Kilobytes on Linux.
}

// Writes the history as the CLI does: rows pending in memory up to the checkpoint limit.
struct HistoryObserver : TuneObserver {
  explicit HistoryObserver(const std::string& path) : history(path, {"memory test"}) {}
  void on_evaluation(long index, const Gains&, const Evaluation& e) override {
    history.add(index, e);
    if (history.rows_due()) history.checkpoint();
  }
  HistoryWriter history;
};

long run(const std::string& algorithm, long budget) {
  TuningProblem problem;
  problem.trajectory = QuinticTrajectory({{0.0, {0.0, 0.0, 0.0}}, {0.05, {0.0, 0.0, 0.01}}});
  problem.options.hold_s = 0.0;
  Scenario scenario;
  scenario.plant = PlantKind::kDesign;
  problem.scenarios = {scenario};
  Evaluator evaluator(problem, 1);
  std::array<bool, kGainCount> free;
  free.fill(true);
  const SearchSpace space(default_gain_bounds(), free, true, published_gains());
  TuneSettings settings;
  settings.algorithm = algorithm;
  settings.budget_rollouts = budget;
  const auto path = std::filesystem::temp_directory_path() / ("quadtune_memory_" + algorithm);
  HistoryObserver observer(path.string());
  const TuneOutcome outcome = run_tune(evaluator, space, settings, observer);
  observer.history.checkpoint();
  return outcome.evaluations;
}

class FlatMemory : public ::testing::TestWithParam<const char*> {};

TEST_P(FlatMemory, TenTimesTheEvaluationsAddNoMemory) {
  const char* algorithm = GetParam();
  run(algorithm, kWarmUp);
  const long after_warm_up = peak_rss_kb();
  const long evaluations = run(algorithm, kLong);
  const long after_long = peak_rss_kb();
  RecordProperty("peak_rss_kb_after_warm_up", std::to_string(after_warm_up));
  RecordProperty("peak_rss_kb_after_long", std::to_string(after_long));
  EXPECT_LE(after_long - after_warm_up, kAllowedGrowthKb)
      << algorithm << ": " << evaluations << " evaluations; peak RSS " << after_warm_up
      << " kB after " << kWarmUp << ", " << after_long << " kB after " << kLong;
  std::printf("%s: peak RSS %ld kB after %ld evaluations, %ld kB after %ld more\n", algorithm,
              after_warm_up, kWarmUp, after_long, evaluations);
}

// CMA-ES (with IPOP restarts doubling the population), random search, and NLopt (a global
// algorithm that uses the whole budget and keeps its own archive).
INSTANTIATE_TEST_SUITE_P(Algorithms, FlatMemory, ::testing::Values("cmaes", "random", "crs2"));

// Peak resident set (kB) of `quadtune tune` with this budget, from wait4's rusage of the child,
// which counts the child's own children too: --plot false leaves out report.html's Python process.
long binary_peak_rss_kb(const std::string& algorithm, long budget) {
  const auto out = std::filesystem::temp_directory_path() / ("quadtune_memory_cli_" + algorithm);
  std::filesystem::remove_all(out);
  const std::string command =
      "exec " + std::string(QUADTUNE_BINARY) + " tune --algo " + algorithm + " --budget " +
      std::to_string(budget) +
      " --plant design --hold 0 --waypoints '0,0,0,0; 0.05,0,0,0.01' --threads 1 --plot false "
      "--out " +
      out.string() + " >/dev/null 2>&1";
  const pid_t pid = fork();
  if (pid == 0) {
    execl("/bin/sh", "sh", "-c", command.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  int status = 0;
  rusage usage{};
  wait4(pid, &status, 0, &usage);
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << command;
  return usage.ru_maxrss;
}

TEST(FlatMemoryBinary, TwentyThousandRolloutsPeakLikeTwoThousand) {
  for (const char* algorithm : {"cmaes"}) {
    const long small = binary_peak_rss_kb(algorithm, kWarmUp);
    const long large = binary_peak_rss_kb(algorithm, kLong);
    std::printf("quadtune tune --algo %s: peak RSS %ld kB at %ld rollouts, %ld kB at %ld\n",
                algorithm, small, kWarmUp, large, kLong);
    EXPECT_LE(large - small, kAllowedGrowthKb) << algorithm;
  }
}

}  // namespace
}  // namespace quadtune
