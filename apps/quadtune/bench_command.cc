// quadtune bench: the throughput figures, as a table or JSON.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <iostream>
#include <optional>
#include <string>

#include <fmt/format.h>
#include <fmt/ostream.h>

#include "bench/controller_rollouts.h"
#include "bench/throughput.h"
#include "apps/quadtune/bench_python.h"
#include "apps/quadtune/bench_report.h"
#include "apps/quadtune/commands.h"
#include "io/option_parsing.h"
#include "io/tune_job.h"
#include "sim/rollout.h"
#include "tuner/tune.h"

namespace quadtune {

namespace {

// The parts of a bench run: the laws of --controller, run_benchmarks' parts, the default tune.
constexpr int kBenchParts = kBenchmarkParts + 3;

// The progress line of a bench run on a terminal, as tune's: the part being timed (of
// kBenchParts), its steps done, the time spent in it and, once a step is done, the time left in
// it at the pace of its steps so far (the parts differ too much for one ETA of the whole run).
class BenchProgressLine {
 public:
  explicit BenchProgressLine(std::ostream& err) : err_(err) {}
  ~BenchProgressLine() {
    if (part_ > 0) fmt::print(err_, "\n");
  }
  BenchProgressLine(const BenchProgressLine&) = delete;
  BenchProgressLine& operator=(const BenchProgressLine&) = delete;

  void show(const BenchProgress& p) {
    const auto now = std::chrono::steady_clock::now();
    if (p.part != name_) {
      name_ = p.part;
      ++part_;
      start_ = now;
    }
    const double spent = std::chrono::duration<double>(now - start_).count();
    std::string steps, left;
    if (p.steps > 0) steps = fmt::format(", {} of {} done", p.done, p.steps);
    if (p.done > 0 && p.done < p.steps) {
      left = fmt::format(", ETA {:.0f} s for this part", spent / p.done * (p.steps - p.done));
    }
    fmt::print(err_, "\r  bench part {} of {}, {}{}, {:.0f} s in it{}{:20}", part_, kBenchParts,
               name_, steps, spent, left, "");
    err_.flush();
  }

 private:
  std::ostream& err_;
  std::string name_;
  int part_ = 0;
  std::chrono::steady_clock::time_point start_;
};

// The default tune, `quadtune tune` with no options (the robust preset), on `fraction` of its
// budget and `threads` threads: its reference flights, search and refinement timed (not the
// validation, whose flights do not depend on the budget), in seconds, scaled to the whole
// budget (CMA-ES and Sbplx take time in proportion to their evaluations).
double time_default_tune(double fraction, int threads) {
  TuneJob job = read_job(read_tune_arguments({"--threads", std::to_string(threads)}));
  const long scenarios = static_cast<long>(job.problem.scenarios.size());
  const long whole = job.settings.budget_rollouts;
  job.settings.budget_rollouts = std::max(
      2 * scenarios, static_cast<long>(std::lround(fraction * static_cast<double>(whole))));
  const auto start = std::chrono::steady_clock::now();
  set_reference_scales(job);
  const SearchSpace space = make_search_space(job);
  Evaluator evaluator(job.problem, threads);
  struct Silent : TuneObserver {
    void on_evaluation(long, const Gains&, const Evaluation&) override {}
  } observer;
  run_tune(evaluator, space, job.settings, observer);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return seconds * static_cast<double>(whole) / static_cast<double>(job.settings.budget_rollouts);
}

// The options a config file may give too, defaulting to BenchSettings'.
po::options_description bench_options() {
  po::options_description options("Benchmark");
  const BenchSettings defaults;
  // clang-format off
  options.add_options()
    ("repetitions", integer(1, 1000)->default_value(defaults.repetitions),
     "timings per figure (the median is reported)")
    ("tune-evaluations", integer(1L, 1000000L)->default_value(defaults.tune_evaluations),
     "evaluations of the timed tune")
    ("tune-scenarios", integer(1, 1000)->default_value(defaults.tune_scenarios),
     "plants per evaluation in the timed tune")
    ("scaling-pairs", integer(1, 1000)->default_value(defaults.scaling_pairs),
     "adjacent 1- and 2-thread tunes timed for the scaling (the median ratio is reported)")
    ("default-tune-fraction", number(Range::open_closed(0.0, 1.0))->default_value(0.25),
     "share of the default tune's budget (quadtune tune with no options, on 2 threads) that is "
     "timed and scaled to the whole")
    ("robust-tune-fraction",
     number(Range::open_closed(0.0, 1.0))->default_value(defaults.robust_tune_fraction),
     "share of the robust tune (16 plants x 3000 candidates, 2 threads) that is timed and "
     "scaled to the whole");
  // clang-format on
  return options;
}

// The settings of run_benchmarks `vm` gives (the options were range-checked as they were parsed).
BenchSettings read_bench_settings(const po::variables_map& vm) {
  BenchSettings s;
  s.repetitions = vm["repetitions"].as<int>();
  s.tune_evaluations = vm["tune-evaluations"].as<long>();
  s.tune_scenarios = vm["tune-scenarios"].as<int>();
  s.scaling_pairs = vm["scaling-pairs"].as<int>();
  s.robust_tune_fraction = vm["robust-tune-fraction"].as<double>();
  return s;
}

// Times what follows the laws of --controller into `f`: run_benchmarks' parts, the default tune
// on `default_fraction` of its budget and Python's Problem.evaluate, each part shown on `line`
// when there is one.
void time_the_rest(const BenchSettings& s, double default_fraction,
                   std::optional<BenchProgressLine>& line, BenchFigures& f) {
  f.report = run_benchmarks(s);
  f.default_tune_fraction = default_fraction;
  if (line) line->show({"the default tune", 0, 1});
  f.default_tune_s = time_default_tune(default_fraction, 2);
  if (line) line->show({"Python's Problem.evaluate", 0, 1});
  f.python = time_python_evaluate(64, s.repetitions, 2);
}

}  // namespace

int bench_command(const CommandContext& context) {
  po::options_description cli("bench");
  // clang-format off
  cli.add_options()
    ("help,h", "show this help")
    ("config", text_list(), "INI file with any bench option")
    ("json", switch_value(), "print one JSON object instead of a table")
    ("controllers-only", switch_value(),
     "time the laws of --controller against the seed's only (the 'controllers' figures)");
  // clang-format on
  const po::options_description options = bench_options();
  const po::variables_map vm = parse_arguments(context.args, cli, options);
  if (vm.count("help")) {
    *context.out
        << "usage: quadtune bench [options]\n\nTimes rollouts and tuning on this machine.\n\n"
        << cli << '\n'
        << options << '\n';
    return 0;
  }
  BenchSettings s = read_bench_settings(vm);
  const bool controllers_only = vm["controllers-only"].as<bool>();
  const bool json = vm["json"].as<bool>();
  std::optional<BenchProgressLine> line;
  if (context.shows_progress_line() && !controllers_only) {
    line.emplace(*context.err);
    s.progress = [&line](const BenchProgress& p) { line->show(p); };
  }
  if (line) line->show({"laws of --controller", 0, 0});

  BenchFigures f;
  f.laws = time_controller_rollouts(s.repetitions, s.batch_flights);
  if (controllers_only) {
    if (json) {
      *context.out << controllers_only_json(f.laws, s.repetitions) << '\n';
    } else {
      print_controllers(*context.out, f.laws, s.repetitions);
    }
    return 0;
  }
  time_the_rest(s, vm["default-tune-fraction"].as<double>(), line, f);
  line.reset();  // Ends the progress line before the report.
  if (json) {
    *context.out << bench_json(s, f) << '\n';
  } else {
    print_bench_table(*context.out, s, f);
  }
  return 0;
}

}  // namespace quadtune
