#include "apps/quadtune/tune_summary.h"

#include <cmath>

#include <fmt/format.h>
#include <fmt/ostream.h>
#include <fmt/ranges.h>

#include "io/json.h"
#include "session/stop_signal.h"
#include "io/tune_outputs.h"
#include "apps/quadtune/tune_report.h"
#include "core/atomic_file.h"
#include "core/build_info.h"
#include "core/controller_structure.h"
#include "tuner/polish.h"

namespace quadtune {

namespace {

// What each training scenario is, what it flies and, with reference scales, its tracking scale.
std::string training_json(const TuneJob& job) {
  std::string out = "[";
  const TuningProblem& p = job.problem;
  for (std::size_t k = 0; k < p.scenarios.size(); ++k) {
    const Scenario& s = p.scenarios[k];
    JsonObject o;
    o.add("kind", to_string(scenario_kind(static_cast<int>(k), job.scenario_set.ranges)))
        .add("trajectory", job.scenario_trajectory_specs[k].empty()
                               ? std::string("own")
                               : job.scenario_trajectory_specs[k])
        .add("mass_scale", s.mismatch.mass_scale)
        .add("inertia_scale", s.mismatch.inertia_scale)
        .add("thrust_coefficient_scale", s.mismatch.thrust_coefficient_scale)
        .add("moment_coefficient_scale", s.mismatch.moment_coefficient_scale)
        .add("motor_time_constant_scale", s.mismatch.motor_time_constant_scale)
        .add("control_delay", s.disturbances.control_delay_steps)
        .add("wind_m_s", s.disturbances.wind.mean_m_s.norm())
        .add("gust_intensity_m_s", s.disturbances.wind.gust_intensity_m_s);
    if (!p.tracking_scales_m.empty()) o.add("tracking_scale_m", p.tracking_scales_m[k]);
    out += (k == 0 ? "" : ", ") + o.str(false);
  }
  return out + "]";
}

// A percentage compares two costs of the same tier only: against a set that pays a constraint or
// failure penalty it would read "100 % lower" whatever the tuned set's performance, so the line
// names what the published set breaks instead.
std::string published_comparison_line(const Evaluation& best, const Evaluation& published,
                                      int scenarios) {
  std::string line = fmt::format("published set cost {:.5g}", published.cost);
  const bool same_tier = (best.failed_flights > 0) == (published.failed_flights > 0) &&
                         (best.violating_flights > 0) == (published.violating_flights > 0);
  if (published.failed_flights > 0 && best.failed_flights == 0) {
    line +=
        fmt::format(": it fails on {} of {} training plants", published.failed_flights, scenarios);
  } else if (published.violating_flights > 0 && best.violating_flights == 0 &&
             best.failed_flights == 0) {
    line += fmt::format(": it breaks a constraint on {} of {} training plants",
                        published.violating_flights, scenarios);
  }
  if (same_tier) {
    const double change = 100.0 * (1.0 - best.cost / published.cost);
    line += fmt::format(": {:.1f} % {}", std::abs(change), change >= 0 ? "lower" : "higher");
  }
  return line;
}

}  // namespace

std::string tune_summary_json(const TuneRunFigures& f) {
  const TuneJob& job = f.job;
  const long scenarios = static_cast<long>(job.problem.scenarios.size());
  JsonObject s;
  s.add("status", to_string(f.state))
      .add("complete", f.state == RunState::kComplete)
      .add("algorithm", job.settings.algorithm)
      .add("seed", job.settings.seed)
      .add("plant", job.flight.plant_name)
      .add("scenarios", scenarios)
      .add("aggregate", to_string(job.problem.aggregate))
      .add("budget", job.settings.budget_rollouts)
      .add("rollouts", f.evaluations * scenarios)
      .add("evaluations", f.evaluations)
      .add("reference_rollouts", f.reference_rollouts)
      .add("threads", job.threads)
      .add("wall_time_s", f.wall_time_s)
      .add("best_cost", f.best.cost)
      .add("published_cost", f.published.cost)
      .add("improvement", 1.0 - f.best.cost / f.published.cost)
      .add_raw("best", evaluation_json(f.best))
      .add_raw("published", evaluation_json(f.published))
      .add_raw("best_gains", gains_json(f.best.gains))
      .add("start_gains", job.flight.gains_source)
      .add("structure", describe(job.flight.gains.structure))
      .add_raw("training", training_json(job))
      .add("searched", fmt::format("{}", fmt::join(f.space.coordinate_names(), ",")));
  if (f.state == RunState::kComplete) {
    s.add("stop_reason", to_string(f.outcome->search.stop_reason))
        .add("optimizer_detail", f.outcome->search.detail);
    if (f.outcome->refine) {
      s.add_raw("refine", refine_json(*f.outcome, job.settings.refine_algorithm));
    }
    if (f.outcome->polish) s.add_raw("polish", polish_json(*f.outcome->polish));
    if (f.validation) s.add_raw("validation", validation_json(*f.validation));
  } else if (f.state == RunState::kInterrupted) {
    s.add("stop_reason", "interrupted").add("signal", signal_name(stop_signal()));
  }
  s.add("refly", "quadtune simulate --config scenario.ini --gains best_gains.ini (in this folder)")
      .add("revision", kGitRevision);
  return s.str() + "\n";
}

void print_tune_result(std::ostream& out, const TuneRunFigures& f) {
  const TuneJob& job = f.job;
  const long scenarios = static_cast<long>(job.problem.scenarios.size());
  const bool complete = f.state == RunState::kComplete;
  const Evaluation& best = f.best;
  fmt::print(out, "{} on {} ({} scenario{}): {} evaluations, {} rollouts{}\n",
             job.settings.algorithm, flight_description(job.flight), scenarios,
             scenarios > 1 ? "s" : "", f.evaluations, f.evaluations * scenarios,
             complete ? "" : " (interrupted)");
  fmt::print(out,
             "best cost {:.5g} on the training plants (tracking {:.4g}, heading {:.4g}, "
             "saturation {:.4g}, chattering {:.4g}, nominal saturation budget {:.4g}, constraint "
             "{:.4g}, failure {:.4g})\n",
             best.cost, best.terms.tracking, best.terms.heading, best.terms.saturation,
             best.terms.chattering, best.nominal_excess, best.terms.constraint, best.terms.failure);
  fmt::print(out, "{}\n",
             published_comparison_line(best, f.published, static_cast<int>(scenarios)));
  if (complete) {
    const OptimizerResult& search = f.outcome->search;
    fmt::print(out, "search stopped: {} after {} of {} rollouts\n", stop_description(search),
               search.evaluations * scenarios, job.settings.budget_rollouts);
    if (f.outcome->refine) {
      fmt::print(out, "refined by {} from the search's best: {} after {} rollouts\n",
                 job.settings.refine_algorithm, stop_description(*f.outcome->refine),
                 f.outcome->refine->evaluations * scenarios);
    }
    if (f.outcome->polish) fmt::print(out, "{}\n", polish_summary_line(*f.outcome->polish));
  }
  if (std::isfinite(best.cost)) {
    fmt::print(out, "{}",
               tune_report(best, f.published, static_cast<int>(scenarios), f.validation,
                           flight_description(job.flight)));
  }
}

TuneFiles::TuneFiles(const RunSession& session, HistoryWriter& history, const TuneJob& job,
                     const SearchSpace& space, const Evaluation& published, long reference_rollouts,
                     std::chrono::steady_clock::time_point start)
    : session_(session),
      history_(history),
      job_(job),
      space_(space),
      published_(published),
      reference_rollouts_(reference_rollouts),
      start_(start) {}

TuneRunFigures TuneFiles::figures(RunState state, const Evaluation& best) const {
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  return {job_,
          space_,
          state,
          history_.rows(),
          reference_rollouts_,
          wall,
          best,
          published_,
          outcome ? &*outcome : nullptr,
          validation ? &*validation : nullptr};
}

void TuneFiles::write(RunState state, const Evaluation& best) const {
  try {
    history_.checkpoint();
    if (std::isfinite(best.cost)) {
      write_file_atomically(session_.path("best_gains.ini"),
                            format_gains_ini(best.gains, {"quadtune tune: best gains",
                                                          fmt::format("cost {}", best.cost)}));
    }
    write_file_atomically(session_.path("summary.json"), tune_summary_json(figures(state, best)));
  } catch (const std::runtime_error& e) {
    throw std::runtime_error(fmt::format(
        "{}; {} holds the run's last checkpoint: continue it with quadtune tune --resume {} "
        "once the cause is gone",
        e.what(), job_.out, job_.out));
  }
}

}  // namespace quadtune
