#include "apps/quadtune/bench_report.h"

#include <cstdint>
#include <limits>

#include <fmt/format.h>
#include <fmt/ostream.h>

#include "bench/phase_split.h"
#include "io/json.h"
#include "core/build_info.h"
#include "sim/rollout.h"

namespace quadtune {

namespace {

// A figure not measured: null in the JSON (a NaN, which JSON cannot hold).
constexpr double kNotMeasured = std::numeric_limits<double>::quiet_NaN();

// Gazebo flies the 65 s trajectory in real time.
constexpr double kGazeboFlightMs = 65000.0;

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

// The end of either JSON object: the laws' figures, the batch width, the repetitions, the
// revision.
JsonObject& add_controllers(JsonObject& json, const std::vector<ControllerRolloutTimes>& laws,
                            int repetitions) {
  return json.add_raw("controllers", controllers_json(laws))
      .add("batch_width", static_cast<std::int64_t>(batch_width()))
      .add("repetitions", repetitions)
      .add("revision", kGitRevision);
}

// The rollout lines of the table: batch and single flights, the reference flight, the phases.
void print_rollout_figures(std::ostream& out, const BenchSettings& s, const BenchReport& r) {
  fmt::print(
      out,
      "65 s flights (the handout's trajectory, without the 5 s hold of simulate and tune), 1 kHz "
      "control, 1 ms RK4; median of {} timings, one thread, batches of {}\n",
      s.repetitions, batch_width());
  fmt::print(out,
             "  crazys  batch {:7.2f} ms ({:5.1f} M steps/s)   alone {:7.2f} ms   {:.0f}x Gazebo\n",
             r.rollout_ms_crazys, r.steps_per_second_crazys / 1e6, r.rollout_ms_crazys_scalar,
             kGazeboFlightMs / r.rollout_ms_crazys);
  fmt::print(out,
             "  crazys with a tune's odometry noise, batch {:7.2f} ms ({:.2f}x the bare flight); "
             "each flight its own noise seed {:.2f} ms ({:.2f}x)\n",
             r.rollout_ms_crazys_noisy, r.rollout_ms_crazys_noisy / r.rollout_ms_crazys,
             r.rollout_ms_crazys_noisy_own_seeds,
             r.rollout_ms_crazys_noisy_own_seeds / r.rollout_ms_crazys);
  fmt::print(out, "  design  batch {:7.2f} ms ({:5.1f} M steps/s)   alone {:7.2f} ms\n",
             r.rollout_ms_design, r.steps_per_second_design / 1e6, r.rollout_ms_design_scalar);
  fmt::print(
      out,
      "  straightforward design flight (reference) {:.2f} ms with our flags, {:.2f} ms with -O3 "
      "-march=native\n",
      r.rollout_ms_design_reference, r.rollout_ms_design_reference_native);
  fmt::print(out,
             "  batch against the reference: crazys {:.3f}x its time ({:.3f}x the native build's), "
             "design {:.3f}x ({:.3f}x)\n",
             r.rollout_ms_crazys / r.rollout_ms_design_reference,
             r.rollout_ms_crazys / r.rollout_ms_design_reference_native,
             r.rollout_ms_design / r.rollout_ms_design_reference,
             r.rollout_ms_design / r.rollout_ms_design_reference_native);
  fmt::print(out,
             "noisy crazys batch rollout by phase, each timed alone on the flight's inputs (ms):\n"
             "  {}\n",
             phase_line(r.phases, r.rollout_ms_crazys_noisy));
}

// The tune lines of the table: scaling, the refinements, the robust and the default tune, Python.
void print_tune_figures(std::ostream& out, const BenchSettings& s, const BenchFigures& f) {
  const BenchReport& r = f.report;
  fmt::print(
      out,
      "tune ({} scenario{}): {:.1f} evaluations/s on 1 thread, {:.1f} on 2; scaling {:.2f}x "
      "(median of {} adjacent pairs, lowest {:.2f}x; {:.2f}x by CPU time, the 2-thread runs got "
      "{:.0f} % of two cores)\n",
      s.tune_scenarios, s.tune_scenarios > 1 ? "s" : "", r.tune_evals_per_second_1t,
      r.tune_evals_per_second_2t, r.tune_scaling_2t, s.scaling_pairs, r.tune_scaling_2t_min,
      r.tune_scaling_2t_cpu, 100.0 * r.tune_cpu_share_2t);
  fmt::print(out,
             "  with the Sbplx refinement in one run (--refine-runs 1): {:.1f} evaluations/s on 2 "
             "threads; scaling {:.2f}x (lowest {:.2f}x)\n",
             r.tune_evals_per_second_2t_one_refine_run, r.tune_scaling_2t_one_refine_run,
             r.tune_scaling_2t_one_refine_run_min);
  fmt::print(out,
             "  with the CMA-ES refinement (--refine cmaes): {:.1f} evaluations/s on 2 threads; "
             "scaling {:.2f}x (lowest {:.2f}x)\n",
             r.tune_evals_per_second_2t_cmaes_refine, r.tune_scaling_2t_cmaes_refine,
             r.tune_scaling_2t_cmaes_refine_min);
  fmt::print(out,
             "robust tune, {} plants x {} candidates on 2 threads: {:.1f} s ({:g} of it timed)\n",
             kRobustTuneScenarios, kRobustTuneCandidates, r.robust_tune_s, s.robust_tune_fraction);
  fmt::print(out,
             "default tune (quadtune tune, the robust preset) on 2 threads: {:.0f} s, its search "
             "and refinement scaled from {:g} of the budget (the validation's flights besides)\n",
             f.default_tune_s, f.default_tune_fraction);
  if (f.python.measured) {
    fmt::print(
        out,
        "Python: quadtune.Problem.evaluate on 64 candidates x 8 plants, 2 threads, {:.1f} ms a "
        "call, {:.1f} ms of it tune's Evaluator ({:.3f}x, the median of the calls' ratios)\n",
        f.python.python_ms, f.python.native_ms, f.python.python_over_native());
  } else {
    fmt::print(out, "Python: Problem.evaluate not measured ({})\n", f.python.note);
  }
}

}  // namespace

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

std::string controllers_only_json(const std::vector<ControllerRolloutTimes>& laws,
                                  int repetitions) {
  JsonObject json;
  return add_controllers(json, laws, repetitions).str();
}

void print_bench_table(std::ostream& out, const BenchSettings& s, const BenchFigures& f) {
  print_rollout_figures(out, s, f.report);
  print_tune_figures(out, s, f);
  print_controllers(out, f.laws, s.repetitions);
  fmt::print(out, "peak memory {:.1f} MB\n", f.report.peak_memory_mb);
}

std::string bench_json(const BenchSettings& s, const BenchFigures& f) {
  const BenchReport& r = f.report;
  const PhaseTimes& p = r.phases;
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
      .add("gazebo_speedup_crazys", kGazeboFlightMs / r.rollout_ms_crazys)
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
      .add("default_tune_s", f.default_tune_s)
      .add("default_tune_fraction", f.default_tune_fraction)
      .add("native_evaluate_ms", f.python.native_ms)
      .add("python_evaluate_ms", f.python.measured ? f.python.python_ms : kNotMeasured)
      .add("python_evaluate_over_native",
           f.python.measured ? f.python.python_over_native() : kNotMeasured)
      .add("peak_memory_mb", r.peak_memory_mb);
  return add_controllers(json, f.laws, s.repetitions).str();
}

}  // namespace quadtune
