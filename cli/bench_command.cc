// quadtune bench: the throughput figures, as a table or JSON.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <iostream>
#include <limits>
#include <optional>
#include <string>

#include <fmt/format.h>
#include <fmt/ostream.h>

#include "bench/controller_rollouts.h"
#include "bench/phase_split.h"
#include "bench/throughput.h"
#include "cli/bench_python.h"
#include "cli/commands.h"
#include "cli/json.h"
#include "cli/option_parsing.h"
#include "cli/tune_job.h"
#include "core/build_info.h"
#include "sim/rollout.h"
#include "tuner/tune.h"

namespace quadtune {

namespace {

// A figure not measured: null in the JSON (a NaN, which JSON cannot hold).
constexpr double kNotMeasured = std::numeric_limits<double>::quiet_NaN();

// {"seed": {"rollout_ms_crazys": ..., "over_seed_crazys": 1, ...}, "sigmoid": {...}, ...}
std::string controllers_json(const std::vector<ControllerRolloutTimes>& laws) {
  JsonObject json;
  for (const ControllerRolloutTimes& t : laws) {
    JsonObject law;
    law.add("rollout_ms_crazys", t.rollout_ms_crazys)
        .add("rollout_ms_design", t.rollout_ms_design)
        .add("over_seed_crazys", t.over_seed_crazys)
        .add("over_seed_design", t.over_seed_design);
    json.add_raw(to_string(t.controller), law.str(false));
  }
  return json.str(false);
}

void print_controllers(std::ostream& out, const std::vector<ControllerRolloutTimes>& laws,
                       int repetitions) {
  fmt::print(out,
             "laws of --controller, batch rollout with their default gains (ms, and the median "
             "over {} repetitions of the ratio to the seed's law in the same repetition):\n",
             repetitions);
  for (const ControllerRolloutTimes& t : laws) {
    fmt::print(out, "  {:<15} crazys {:6.2f} ms ({:.3f}x)   design {:6.2f} ms ({:.3f}x)\n",
               to_string(t.controller), t.rollout_ms_crazys, t.over_seed_crazys,
               t.rollout_ms_design, t.over_seed_design);
  }
}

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

}  // namespace

int bench_command(const CommandContext& context) {
  po::options_description cli("bench");
  po::options_description options("Benchmark");
  const BenchSettings defaults;
  // clang-format off
  cli.add_options()
    ("help,h", "show this help")
    ("config", text_list(), "INI file with any bench option")
    ("json", switch_value(), "print one JSON object instead of a table")
    ("controllers-only", switch_value(),
     "time the laws of --controller against the seed's only (the 'controllers' figures)");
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
  const po::variables_map vm = parse_arguments(context.args, cli, options);
  if (vm.count("help")) {
    *context.out
        << "usage: quadtune bench [options]\n\nTimes rollouts and tuning on this machine.\n\n"
        << cli << '\n'
        << options << '\n';
    return 0;
  }
  BenchSettings s;
  s.repetitions = vm["repetitions"].as<int>();
  s.tune_evaluations = vm["tune-evaluations"].as<long>();
  s.tune_scenarios = vm["tune-scenarios"].as<int>();
  s.scaling_pairs = vm["scaling-pairs"].as<int>();
  s.robust_tune_fraction = vm["robust-tune-fraction"].as<double>();
  const bool controllers_only = vm["controllers-only"].as<bool>();
  std::optional<BenchProgressLine> line;
  if (context.shows_progress_line() && !controllers_only) {
    line.emplace(*context.err);
    s.progress = [&line](const BenchProgress& p) { line->show(p); };
  }
  if (line) line->show({"laws of --controller", 0, 0});

  const std::vector<ControllerRolloutTimes> laws =
      time_controller_rollouts(s.repetitions, s.batch_flights);
  if (controllers_only) {
    if (vm["json"].as<bool>()) {
      JsonObject json;
      json.add_raw("controllers", controllers_json(laws))
          .add("batch_width", static_cast<std::int64_t>(batch_width()))
          .add("repetitions", s.repetitions)
          .add("revision", kGitRevision);
      *context.out << json.str() << '\n';
    } else {
      print_controllers(*context.out, laws, s.repetitions);
    }
    return 0;
  }
  const BenchReport r = run_benchmarks(s);
  const double default_fraction = vm["default-tune-fraction"].as<double>();
  if (line) line->show({"the default tune", 0, 1});
  const double default_tune_s = time_default_tune(default_fraction, 2);
  if (line) line->show({"Python's Problem.evaluate", 0, 1});
  const PythonEvaluateTiming python = time_python_evaluate(64, s.repetitions, 2);
  line.reset();  // Ends the progress line before the report.

  const double gazebo_ms = 65000.0;  // Gazebo flies the 65 s trajectory in real time.
  const PhaseTimes& p = r.phases;
  if (vm["json"].as<bool>()) {
    JsonObject json;
    json.add("steps_per_second_crazys", r.steps_per_second_crazys)
        .add("steps_per_second_design", r.steps_per_second_design)
        .add("rollout_ms_crazys", r.rollout_ms_crazys)
        .add("rollout_ms_design", r.rollout_ms_design)
        .add("rollout_ms_crazys_noisy", r.rollout_ms_crazys_noisy)
        .add("noisy_over_bare_crazys", r.rollout_ms_crazys_noisy / r.rollout_ms_crazys)
        .add("rollout_ms_crazys_noisy_own_seeds", r.rollout_ms_crazys_noisy_own_seeds)
        .add("noisy_own_seeds_over_bare_crazys",
             r.rollout_ms_crazys_noisy_own_seeds / r.rollout_ms_crazys)
        .add("steps_per_second_crazys_scalar", r.steps_per_second_crazys_scalar)
        .add("steps_per_second_design_scalar", r.steps_per_second_design_scalar)
        .add("rollout_ms_crazys_scalar", r.rollout_ms_crazys_scalar)
        .add("rollout_ms_design_scalar", r.rollout_ms_design_scalar)
        .add("rollout_ms_design_reference", r.rollout_ms_design_reference)
        .add("design_speedup_over_reference", r.rollout_ms_design_reference / r.rollout_ms_design)
        .add("rollout_ms_design_reference_native", r.rollout_ms_design_reference_native)
        .add("crazys_over_reference", r.rollout_ms_crazys / r.rollout_ms_design_reference)
        .add("design_over_reference", r.rollout_ms_design / r.rollout_ms_design_reference)
        .add("crazys_over_reference_native",
             r.rollout_ms_crazys / r.rollout_ms_design_reference_native)
        .add("design_over_reference_native",
             r.rollout_ms_design / r.rollout_ms_design_reference_native)
        .add("phase_ms_plant", p.plant_ms)
        .add("phase_ms_odometry", p.odometry_ms)
        .add("phase_ms_controller", p.controller_ms)
        .add("phase_ms_noise", p.noise_ms)
        .add("phase_ms_metrics", p.metrics_ms)
        .add("phase_ms_rest", loop_rest_ms(p, r.rollout_ms_crazys_noisy))
        .add("gazebo_speedup_crazys", gazebo_ms / r.rollout_ms_crazys)
        .add("tune_evals_per_second_1t", r.tune_evals_per_second_1t)
        .add("tune_evals_per_second_2t", r.tune_evals_per_second_2t)
        .add("tune_scaling_2t", r.tune_scaling_2t)
        .add("tune_scaling_2t_min", r.tune_scaling_2t_min)
        .add("tune_scaling_2t_cpu", r.tune_scaling_2t_cpu)
        .add("tune_cpu_share_2t", r.tune_cpu_share_2t)
        .add("tune_evals_per_second_2t_one_refine_run", r.tune_evals_per_second_2t_one_refine_run)
        .add("tune_scaling_2t_one_refine_run", r.tune_scaling_2t_one_refine_run)
        .add("tune_scaling_2t_one_refine_run_min", r.tune_scaling_2t_one_refine_run_min)
        .add("tune_evals_per_second_2t_cmaes_refine", r.tune_evals_per_second_2t_cmaes_refine)
        .add("tune_scaling_2t_cmaes_refine", r.tune_scaling_2t_cmaes_refine)
        .add("tune_scaling_2t_cmaes_refine_min", r.tune_scaling_2t_cmaes_refine_min)
        .add("tune_scenarios", s.tune_scenarios)
        .add("robust_tune_s", r.robust_tune_s)
        .add("robust_tune_fraction", s.robust_tune_fraction)
        .add("default_tune_s", default_tune_s)
        .add("default_tune_fraction", default_fraction)
        .add("native_evaluate_ms", python.native_ms)
        .add("python_evaluate_ms", python.measured ? python.python_ms : kNotMeasured)
        .add("python_evaluate_over_native",
             python.measured ? python.python_over_native() : kNotMeasured)
        .add("peak_memory_mb", r.peak_memory_mb)
        .add_raw("controllers", controllers_json(laws))
        .add("batch_width", static_cast<std::int64_t>(batch_width()))
        .add("repetitions", s.repetitions)
        .add("revision", kGitRevision);
    *context.out << json.str() << '\n';
    return 0;
  }
  fmt::print(
      *context.out,
      "65 s flights (the handout's trajectory, without the 5 s hold of simulate and tune), 1 kHz "
      "control, 1 ms RK4; median of {} timings, one thread, batches of {}\n",
      s.repetitions, batch_width());
  fmt::print(*context.out,
             "  crazys  batch {:7.2f} ms ({:5.1f} M steps/s)   alone {:7.2f} ms   {:.0f}x Gazebo\n",
             r.rollout_ms_crazys, r.steps_per_second_crazys / 1e6, r.rollout_ms_crazys_scalar,
             gazebo_ms / r.rollout_ms_crazys);
  fmt::print(*context.out,
             "  crazys with a tune's odometry noise, batch {:7.2f} ms ({:.2f}x the bare flight); "
             "each flight its own noise seed {:.2f} ms ({:.2f}x)\n",
             r.rollout_ms_crazys_noisy, r.rollout_ms_crazys_noisy / r.rollout_ms_crazys,
             r.rollout_ms_crazys_noisy_own_seeds,
             r.rollout_ms_crazys_noisy_own_seeds / r.rollout_ms_crazys);
  fmt::print(*context.out, "  design  batch {:7.2f} ms ({:5.1f} M steps/s)   alone {:7.2f} ms\n",
             r.rollout_ms_design, r.steps_per_second_design / 1e6, r.rollout_ms_design_scalar);
  fmt::print(
      *context.out,
      "  straightforward design flight (reference) {:.2f} ms with our flags, {:.2f} ms with -O3 "
      "-march=native\n",
      r.rollout_ms_design_reference, r.rollout_ms_design_reference_native);
  fmt::print(*context.out,
             "  batch against the reference: crazys {:.3f}x its time ({:.3f}x the native build's), "
             "design {:.3f}x ({:.3f}x)\n",
             r.rollout_ms_crazys / r.rollout_ms_design_reference,
             r.rollout_ms_crazys / r.rollout_ms_design_reference_native,
             r.rollout_ms_design / r.rollout_ms_design_reference,
             r.rollout_ms_design / r.rollout_ms_design_reference_native);
  fmt::print(*context.out,
             "noisy crazys batch rollout by phase, each timed alone on the flight's inputs (ms):\n"
             "  {}\n",
             phase_line(p, r.rollout_ms_crazys_noisy));
  fmt::print(
      *context.out,
      "tune ({} scenario{}): {:.1f} evaluations/s on 1 thread, {:.1f} on 2; scaling {:.2f}x "
      "(median of {} adjacent pairs, lowest {:.2f}x; {:.2f}x by CPU time, the 2-thread runs got "
      "{:.0f} % of two cores)\n",
      s.tune_scenarios, s.tune_scenarios > 1 ? "s" : "", r.tune_evals_per_second_1t,
      r.tune_evals_per_second_2t, r.tune_scaling_2t, s.scaling_pairs, r.tune_scaling_2t_min,
      r.tune_scaling_2t_cpu, 100.0 * r.tune_cpu_share_2t);
  fmt::print(*context.out,
             "  with the Sbplx refinement in one run (--refine-runs 1): {:.1f} evaluations/s on 2 "
             "threads; scaling {:.2f}x (lowest {:.2f}x)\n",
             r.tune_evals_per_second_2t_one_refine_run, r.tune_scaling_2t_one_refine_run,
             r.tune_scaling_2t_one_refine_run_min);
  fmt::print(*context.out,
             "  with the CMA-ES refinement (--refine cmaes): {:.1f} evaluations/s on 2 threads; "
             "scaling {:.2f}x (lowest {:.2f}x)\n",
             r.tune_evals_per_second_2t_cmaes_refine, r.tune_scaling_2t_cmaes_refine,
             r.tune_scaling_2t_cmaes_refine_min);
  fmt::print(*context.out,
             "robust tune, {} plants x {} candidates on 2 threads: {:.1f} s ({:g} of it timed)\n",
             kRobustTuneScenarios, kRobustTuneCandidates, r.robust_tune_s, s.robust_tune_fraction);
  fmt::print(*context.out,
             "default tune (quadtune tune, the robust preset) on 2 threads: {:.0f} s, its search "
             "and refinement scaled from {:g} of the budget (the validation's flights besides)\n",
             default_tune_s, default_fraction);
  if (python.measured) {
    fmt::print(
        *context.out,
        "Python: quadtune.Problem.evaluate on 64 candidates x 8 plants, 2 threads, {:.1f} ms a "
        "call, {:.1f} ms of it tune's Evaluator ({:.3f}x, the median of the calls' ratios)\n",
        python.python_ms, python.native_ms, python.python_over_native());
  } else {
    fmt::print(*context.out, "Python: Problem.evaluate not measured ({})\n", python.note);
  }
  print_controllers(*context.out, laws, s.repetitions);
  fmt::print(*context.out, "peak memory {:.1f} MB\n", r.peak_memory_mb);
  return 0;
}

}  // namespace quadtune
