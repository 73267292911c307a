// quadtune bench: the throughput figures, as a table or JSON.
#include <iostream>

#include <fmt/format.h>
#include <fmt/ostream.h>

#include "bench/throughput.h"
#include "cli/commands.h"
#include "cli/json.h"
#include "cli/option_parsing.h"
#include "core/build_info.h"
#include "sim/rollout.h"

namespace quadtune {

int run_bench(const CommandContext& context) {
  po::options_description cli("bench");
  po::options_description options("Benchmark");
  const BenchSettings defaults;
  // clang-format off
  cli.add_options()
    ("help,h", "show this help")
    ("config", text_list(), "INI file with any bench option")
    ("json", switch_value(), "print one JSON object instead of a table");
  options.add_options()
    ("repetitions", integer(1, 1000)->default_value(defaults.repetitions),
     "timings per figure (the median is reported)")
    ("tune-evaluations", integer(1L, 1000000L)->default_value(defaults.tune_evaluations),
     "evaluations of the timed tune")
    ("tune-scenarios", integer(1, 1000)->default_value(defaults.tune_scenarios),
     "plants per evaluation in the timed tune");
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

  const BenchReport r = run_benchmarks(s);
  const double gazebo_ms = 65000.0;  // Gazebo flies the 65 s trajectory in real time.
  if (vm["json"].as<bool>()) {
    JsonObject json;
    json.add("steps_per_second_crazys", r.steps_per_second_crazys)
        .add("steps_per_second_design", r.steps_per_second_design)
        .add("rollout_ms_crazys", r.rollout_ms_crazys)
        .add("rollout_ms_design", r.rollout_ms_design)
        .add("steps_per_second_crazys_scalar", r.steps_per_second_crazys_scalar)
        .add("steps_per_second_design_scalar", r.steps_per_second_design_scalar)
        .add("rollout_ms_crazys_scalar", r.rollout_ms_crazys_scalar)
        .add("rollout_ms_design_scalar", r.rollout_ms_design_scalar)
        .add("rollout_ms_design_reference", r.rollout_ms_design_reference)
        .add("design_speedup_over_reference", r.rollout_ms_design_reference / r.rollout_ms_design)
        .add("gazebo_speedup_crazys", gazebo_ms / r.rollout_ms_crazys)
        .add("tune_evals_per_second_1t", r.tune_evals_per_second_1t)
        .add("tune_evals_per_second_2t", r.tune_evals_per_second_2t)
        .add("tune_scaling_2t", r.tune_evals_per_second_2t / r.tune_evals_per_second_1t)
        .add("tune_scenarios", s.tune_scenarios)
        .add("peak_memory_mb", r.peak_memory_mb)
        .add("batch_width", static_cast<std::int64_t>(kBatchWidth))
        .add("repetitions", s.repetitions)
        .add("revision", kGitRevision);
    *context.out << json.str() << '\n';
    return 0;
  }
  fmt::print(*context.out,
             "65 s flights (the handout's trajectory, without the 5 s hold of simulate and "
             "tune), 1 kHz control, 1 ms RK4; median of {} timings, one thread\n",
             s.repetitions);
  fmt::print(*context.out,
             "  crazys  batch {:7.2f} ms ({:5.1f} M steps/s)   alone {:7.2f} ms   {:.0f}x Gazebo\n",
             r.rollout_ms_crazys, r.steps_per_second_crazys / 1e6, r.rollout_ms_crazys_scalar,
             gazebo_ms / r.rollout_ms_crazys);
  fmt::print(*context.out,
             "  design  batch {:7.2f} ms ({:5.1f} M steps/s)   alone {:7.2f} ms   reference "
             "{:.2f} ms\n",
             r.rollout_ms_design, r.steps_per_second_design / 1e6, r.rollout_ms_design_scalar,
             r.rollout_ms_design_reference);
  fmt::print(*context.out,
             "tune ({} scenario{}): {:.1f} evaluations/s on 1 thread, {:.1f} on 2 ({:.2f}x)\n",
             s.tune_scenarios, s.tune_scenarios > 1 ? "s" : "", r.tune_evals_per_second_1t,
             r.tune_evals_per_second_2t, r.tune_evals_per_second_2t / r.tune_evals_per_second_1t);
  fmt::print(*context.out, "peak memory {:.1f} MB\n", r.peak_memory_mb);
  return 0;
}

}  // namespace quadtune
