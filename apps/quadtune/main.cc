// quadtune: tune the gains of a quadrotor sliding-mode controller on a fast simulator.
#include <chrono>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include <fmt/format.h>

#include "apps/quadtune/commands.h"
#include "session/stop_signal.h"
#include "io/usage_error.h"
#include "core/build_info.h"
#include "tuner/flight_runner.h"
#ifdef QUADTUNE_WITH_MPI
#include "cluster/mpi_job.h"
#endif

namespace {

constexpr const char* kUsage = R"(usage: quadtune <command> [options]

commands:
  tune       search the gains for the lowest cost (the default run tunes the CrazyS plant)
  pareto     the trade-off front of the gains (tracking, heading, chattering, saturation, ...)
  simulate   fly the controller once and print its metrics
  optbench   evaluations an optimiser needs on sphere, ellipsoid, rosenbrock or rastrigin
  sweep      fly a grid over gains, plants and disturbances into a CSV table
  bench      time rollouts and tuning on this machine
  export     write gains as a ROS parameter file, Python constants, JSON or C++
  identify   fit plant parameters to a recorded flight and write the plant file
  report     write report.html, a page with the figures and tables of a tune or pareto run

Exit codes: 0 success, 1 failure at run time, 2 usage error.
)";

// A test hook, for the tests that act on a running command from outside (a signal, a killed MPI
// rank) and must not race its clock: with QUADTUNE_TEST_HOLD_BEFORE_BATCH=N:FILE in the
// environment, the process (rank 0) creates FILE.held before its Nth batch of flights and waits
// until FILE exists, or a stop signal came (session/stop_signal.h), or 120 s passed, before it flies
// it. The batches before are flown and checkpointed as always.
class HoldingRunner : public quadtune::FlightRunner {
 public:
  HoldingRunner(quadtune::FlightRunner* inner, long batch, std::string file)
      : inner_(inner), batch_(batch), file_(std::move(file)) {}
  void fly(const quadtune::RolloutInputs* const* inputs, std::size_t count,
           quadtune::RolloutResult* results, int threads) override {
    if (++flown_ == batch_) {
      std::ofstream(file_ + ".held") << "held before batch " << batch_ << "\n";
      const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
      while (!std::filesystem::exists(file_) && quadtune::stop_signal() == 0 &&
             std::chrono::steady_clock::now() < deadline) {
        std::this_thread::sleep_for(std::chrono::milliseconds(5));
      }
    }
    if (inner_ != nullptr) {
      inner_->fly(inputs, count, results, threads);
    } else {
      quadtune::fly_here(inputs, count, results, threads);
    }
  }

 private:
  quadtune::FlightRunner* inner_;
  long batch_;
  std::string file_;
  long flown_ = 0;
};

// The hook QUADTUNE_TEST_HOLD_BEFORE_BATCH asks for around `inner` (nullptr: fly_here), if any.
std::optional<HoldingRunner> test_hold(quadtune::FlightRunner* inner) {
  const char* hold = std::getenv("QUADTUNE_TEST_HOLD_BEFORE_BATCH");
  if (hold == nullptr) return std::nullopt;
  const std::string spec = hold;
  const auto colon = spec.find(':');
  if (colon == std::string::npos) return std::nullopt;
  return std::optional<HoldingRunner>(
      std::in_place, inner, std::atol(spec.substr(0, colon).c_str()), spec.substr(colon + 1));
}

}  // namespace

namespace {

int run(int argc, char** argv);

}  // namespace

int main(int argc, char** argv) {
#ifdef QUADTUNE_WITH_MPI
  // Under mpirun or srun: rank 0 runs the command, the other ranks fly its batches.
  if (quadtune::MpiJob::launched_by_mpi()) {
    std::optional<quadtune::MpiJob> joined;
    try {
      joined.emplace(&argc, &argv);
    } catch (const std::exception& e) {
      fmt::print(stderr, "quadtune: cannot run under MPI: {}\n", e.what());
      return 1;
    }
    quadtune::MpiJob& job = *joined;
    if (job.rank() != 0) return job.serve();
    std::optional<HoldingRunner> held = test_hold(&job.runner());
    quadtune::install_flight_runner(held ? &*held : &job.runner());
    const int code = run(argc, argv);
    quadtune::install_flight_runner(nullptr);
    const quadtune::MpiRunnerStats& s = job.stats();
    if (job.size() > 1 && s.batches > 0) {
      fmt::print(stderr,
                 "quadtune: {} MPI ranks flew {} rollouts in {} batches, {:.1f} kB to the other "
                 "ranks and {:.1f} kB back per batch; the busiest rank flew {:.2f}x the mean\n",
                 job.size(), s.flights, s.batches, s.bytes_sent / s.batches / 1e3,
                 s.bytes_received / s.batches / 1e3, s.busiest_s / s.mean_busy_s);
    }
    return code;
  }
#endif
  std::optional<HoldingRunner> held = test_hold(nullptr);
  if (held) quadtune::install_flight_runner(&*held);
  const int code = run(argc, argv);
  quadtune::install_flight_runner(nullptr);
  return code;
}

namespace {

int run(int argc, char** argv) {
  using namespace quadtune;
  const std::vector<std::string> words(argv + 1, argv + argc);
  std::string command_line = "quadtune";
  for (const std::string& w : words) command_line += " " + w;
  if (words.empty() || words[0] == "--help" || words[0] == "-h" || words[0] == "help") {
    std::cout << kUsage;
    return words.empty() ? 2 : 0;
  }
  if (words[0] == "--version") {
    fmt::print("quadtune {} ({})\n", kVersion, kGitRevision);
    return 0;
  }
  CommandContext context;
  context.args.assign(words.begin() + 1, words.end());
  context.command_line = command_line;
  try {
    return run_command(words[0], context);
  } catch (const UsageError& e) {
    fmt::print(stderr, "quadtune {}: error: {}\n", one_line(words[0]), one_line(e.what()));
    return 2;
  } catch (const std::exception& e) {
    fmt::print(stderr, "quadtune {}: failed: {}\n", one_line(words[0]), one_line(e.what()));
    return 1;
  } catch (...) {
    fmt::print(stderr, "quadtune {}: failed: an unknown error\n", one_line(words[0]));
    return 1;
  }
}

}  // namespace
