#include "apps/quadtune/pareto_run.h"

#include <signal.h>

#include <algorithm>
#include <limits>

#include <fmt/format.h>
#include <fmt/ostream.h>
#include <fmt/ranges.h>

#include "io/json.h"
#include "session/stop_signal.h"
#include "sweep/tune_validation.h"
#include "core/atomic_file.h"
#include "core/build_info.h"

namespace quadtune {

namespace {

// The objectives of a point by name, in physical units.
std::string objectives_json(const std::vector<GainObjective>& objectives, const GainPoint& p) {
  JsonObject o;
  for (std::size_t i = 0; i < objectives.size(); ++i) o.add(to_string(objectives[i]), p.values[i]);
  return o.str(false);
}

std::string numbers_json(const std::vector<double>& values) {
  std::string out = "[";
  for (std::size_t i = 0; i < values.size(); ++i) {
    out += (i ? ", " : "") + json_number(values[i]);
  }
  return out + "]";
}

std::vector<FitnessVector> fitness_of(const std::vector<const ParetoRecord*>& front) {
  std::vector<FitnessVector> fitness;
  for (const ParetoRecord* r : front) fitness.push_back(r->point.fitness);
  return fitness;
}

}  // namespace

ParetoRun::ParetoRun(const RunSession& session, HistoryWriter& all, const ParetoJob& job,
                     const std::vector<std::string>& header, const ParetoLog& log,
                     ParetoReferences references, std::chrono::steady_clock::time_point start,
                     const CommandContext& context)
    : session_(session),
      all_(all),
      job_(job),
      header_(header),
      log_(log),
      references_(std::move(references)),
      context_(context),
      planned_(planned_evaluations(job.search)),
      start_(start),
      last_checkpoint_(std::chrono::steady_clock::now()),
      hypervolume_history_(hypervolume_by_generation(job.objectives.size())),
      seen_(static_cast<long>(log.rows.size())) {}

void ParetoRun::add_batch(const std::vector<ParetoRecord>& batch) {
  for (const ParetoRecord& r : batch) all_.add_row(pareto_row(r, nullptr, false));
  state_.add(batch);
  seen_ += static_cast<long>(batch.size());
  const long interrupt_after = job_.base.interrupt_after;
  if (interrupt_after > 0 && seen_ >= interrupt_after &&
      seen_ - static_cast<long>(batch.size()) < interrupt_after) {
    ::raise(SIGINT);
  }
}

void ParetoRun::add_replayed(long first, long count) {
  state_.add({log_.rows.begin() + first, log_.rows.begin() + first + count});
}

void ParetoRun::end_generation(int done, const MooResult& now) {
  const long scenarios = static_cast<long>(job_.base.problem.scenarios.size());
  completed_generations_ = done;
  if (hypervolume_history_) {
    hv_history_.emplace_back(now.evaluations * scenarios, state_.hypervolume(job_.reference));
  }
  const auto t = std::chrono::steady_clock::now();
  const bool caught_up = now.evaluations >= static_cast<long>(log_.rows.size());
  if (caught_up && (std::chrono::duration<double>(t - last_checkpoint_).count() >=
                        job_.base.checkpoint_seconds ||
                    all_.rows_due())) {
    write(RunState::kRunning);
    last_checkpoint_ = t;
  }
  if (context_.progress) {
    context_.progress({now.evaluations, planned_, std::numeric_limits<double>::quiet_NaN()});
  } else if (context_.shows_progress_line()) {
    fmt::print(*context_.err, "\r  generation {:>4}/{}  {:>6}/{} evaluations  front {:>4}   ", done,
               job_.search.generations, now.evaluations, planned_, state_.records.size());
  }
}

void ParetoRun::validate_front() {
  std::vector<Gains> sets;
  for (const ParetoRecord* r : state_.front()) sets.push_back(r->point.evaluation.gains);
  validation_ = validate_gain_sets(job_.base, sets, job_.base.threads);
}

void ParetoRun::write(RunState state) const {
  all_.checkpoint();
  const std::vector<const ParetoRecord*> front = state_.front();
  // front.csv: one row per point, validation figures once the run is complete.
  std::string table;
  for (const std::string& line : header_) table += "# " + line + "\n";
  table += pareto_header_row(job_.objectives, true, job_.base.flight.gains.controller);
  for (std::size_t k = 0; k < front.size(); ++k) {
    table += pareto_row(*front[k], validation_.empty() ? nullptr : &validation_[k], true);
  }
  write_file_atomically(session_.path("front.csv"), table);
  std::optional<std::size_t> knee;
  if (!front.empty()) {
    knee = knee_index(fitness_of(front));
    const GainPoint& p = front[*knee]->point;
    std::vector<std::string> comments = {
        "quadtune pareto: the knee of the front (nearest the ideal point, objectives scaled to "
        "[0, 1] over the front)",
        fmt::format("front.csv index {}", p.index)};
    for (std::size_t i = 0; i < job_.objectives.size(); ++i) {
      comments.push_back(fmt::format("{} {}", to_string(job_.objectives[i]), p.values[i]));
    }
    write_file_atomically(session_.path("knee.ini"),
                          format_gains_ini(p.evaluation.gains, comments));
  }
  write_file_atomically(session_.path("summary.json"), summary_json(state, front, knee));
}

std::string ParetoRun::summary_json(RunState state, const std::vector<const ParetoRecord*>& front,
                                    std::optional<std::size_t> knee) const {
  const TuneJob& base = job_.base;
  const long scenarios = static_cast<long>(base.problem.scenarios.size());
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  JsonObject columns, reference;
  for (std::size_t i = 0; i < job_.objectives.size(); ++i) {
    columns.add(to_string(job_.objectives[i]), objective_column(job_.objectives[i]));
    reference.add(to_string(job_.objectives[i]), job_.reference[i]);
  }
  JsonObject hv;
  std::string history = "[";
  for (std::size_t g = 0; g < hv_history_.size(); ++g) {
    history += fmt::format("{}[{}, {}]", g ? ", " : "", hv_history_[g].first,
                           json_number(hv_history_[g].second));
  }
  hv.add("value", state_.hypervolume(job_.reference))
      .add_raw("reference_scales", reference.str(false))
      .add("space",
           "the fitness_ columns of front.csv: each objective over its cost scale; only points "
           "below the reference in every objective count");
  if (hypervolume_history_) hv.add_raw("by_generation", history + "]");
  JsonObject s;
  s.add("status", to_string(state))
      .add("complete", state == RunState::kComplete)
      .add("algorithm", job_.search.algorithm)
      .add("seed", job_.search.seed)
      .add_raw("objectives", columns.str(false))
      .add("plant", base.flight.plant_name)
      .add("scenarios", scenarios)
      .add("aggregate", to_string(base.problem.aggregate))
      .add("population", job_.search.population)
      .add("generations_planned", job_.search.generations)
      .add("generations", completed_generations_)
      .add("budget", job_.budget_rollouts)
      .add("evaluations", all_.rows())
      .add("rollouts", all_.rows() * scenarios)
      .add("reference_rollouts", references_.rollouts)
      .add("threads", base.threads)
      .add("wall_time_s", wall)
      .add("front_points", static_cast<std::int64_t>(front.size()))
      .add("feasible_evaluations", state_.feasible)
      .add("violating_evaluations", state_.violating)
      .add("failed_evaluations", state_.failed)
      .add("front_is_feasible", state_.feasible > 0)
      .add_raw("hypervolume", hv.str(false));
  auto reference_json = [&](const GainPoint& p) {
    JsonObject o;
    o.add_raw("objectives", objectives_json(job_.objectives, p))
        .add_raw("fitness", numbers_json(p.fitness))
        .add("feasibility", to_string(feasibility(p.evaluation)))
        .add_raw("gains", gains_json(p.evaluation.gains));
    return o.str(false);
  };
  s.add_raw("published", reference_json(references_.published));
  JsonObject marked;
  for (std::size_t k = 0; k < references_.marks.size(); ++k) {
    marked.add_raw(job_.mark_labels[k], reference_json(references_.marks[k]));
  }
  s.add_raw("marks", marked.str(false));
  if (knee) {
    const GainPoint& p = front[*knee]->point;
    JsonObject k;
    k.add("index", static_cast<std::int64_t>(p.index))
        .add_raw("objectives", objectives_json(job_.objectives, p))
        .add_raw("gains", gains_json(p.evaluation.gains));
    s.add_raw("knee", k.str(false));
  }
  if (state == RunState::kInterrupted) {
    s.add("stop_reason", "interrupted").add("signal", signal_name(stop_signal()));
  }
  s.add("refly", "quadtune simulate --config scenario.ini --gains knee.ini (in this folder)")
      .add("revision", kGitRevision);
  return s.str() + "\n";
}

void ParetoRun::print_result(std::ostream& out, bool complete) const {
  const long scenarios = static_cast<long>(job_.base.problem.scenarios.size());
  fmt::print(out, "{} on {} ({} training plant{}): {} evaluations, {} rollouts{}\n",
             job_.search.algorithm, flight_description(job_.base.flight), scenarios,
             scenarios > 1 ? "s" : "", all_.rows(), all_.rows() * scenarios,
             complete ? "" : " (interrupted)");
  fmt::print(out, "evaluations: {} feasible, {} violating a constraint, {} failing a flight\n",
             state_.feasible, state_.violating, state_.failed);
  const std::vector<const ParetoRecord*> front = state_.front();
  fmt::print(out, "front: {} points{}\n", front.size(),
             state_.feasible > 0 ? "" : " (none feasible: the least violating)");
  for (std::size_t i = 0; i < job_.objectives.size() && !front.empty(); ++i) {
    double lo = front.front()->point.values[i], hi = lo;
    for (const ParetoRecord* r : front) {
      lo = std::min(lo, r->point.values[i]);
      hi = std::max(hi, r->point.values[i]);
    }
    fmt::print(out, "  {:<15} {:.4g} .. {:.4g}   (published {:.4g})\n",
               to_string(job_.objectives[i]), lo, hi, references_.published.values[i]);
  }
  if (!front.empty()) {
    const GainPoint& knee = front[knee_index(fitness_of(front))]->point;
    std::vector<std::string> values;
    for (std::size_t i = 0; i < job_.objectives.size(); ++i) {
      values.push_back(fmt::format("{} {:.4g}", to_string(job_.objectives[i]), knee.values[i]));
    }
    fmt::print(out, "knee (evaluation {}): {}; {}knee.ini\n", knee.index, fmt::join(values, ", "),
               session_.path(""));
  }
}

}  // namespace quadtune
