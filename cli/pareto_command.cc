// quadtune pareto: the trade-off front of the gains on pagmo2's multi-objective algorithms, and
// `pareto --pick DIR` choosing a point of it.
//
// The run mirrors tune's (cli/tune_command.cc) and shares its folder handling (cli/run_folder.h):
// config.ini and scenario.ini first, all.csv growing by whole rows, front.csv, knee.ini and
// summary.json rewritten at every checkpoint (every --checkpoint-seconds, between generations),
// the summary last so that one saying "complete" vouches for the others. SIGINT and SIGTERM stop
// the run after the generation in flight with every file complete (exit 128 + signal).
//
// Resume. `pareto --resume DIR` is a deterministic replay, as tune's: the options come from
// DIR/config.ini, pagmo's algorithm runs again from the start with the same seeds, and the rows of
// DIR/all.csv answer its first requests (the gains each point maps to checked bit for bit against
// the row's, the row's fitness returned), so the run goes on exactly as the uninterrupted run
// would have and ends with the same all.csv, front.csv and knee.ini.
#include <signal.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <limits>
#include <map>
#include <optional>

#include <fmt/format.h>
#include <fmt/ostream.h>
#include <fmt/ranges.h>

#include "cli/commands.h"
#include "cli/cost_options.h"
#include "cli/front_plot.h"
#include "cli/json.h"
#include "cli/pareto_job.h"
#include "cli/pareto_outputs.h"
#include "cli/pareto_pick.h"
#include "cli/run_folder.h"
#include "cli/run_lock.h"
#include "cli/run_report.h"
#include "cli/stop_signal.h"
#include "cli/tune_outputs.h"
#include "cli/tune_report.h"
#include "cli/usage_error.h"
#include "core/atomic_file.h"
#include "core/build_info.h"
#include "pareto/front.h"

namespace quadtune {

namespace {

namespace fs = std::filesystem;

const std::vector<std::string> kOutputFiles = {"all.csv",    "front.csv",    "summary.json",
                                               "config.ini", "scenario.ini", "knee.ini",
                                               "front.png",  "report.html"};

const char* kHelp =
    "usage: quadtune pareto [options]\n"
    "       quadtune pareto --resume DIR [--threads N]\n"
    "       quadtune pareto --pick DIR [--max-rms M] [--max-saturation S] [--max-chattering C]\n"
    "                       [--prefer knee|OBJECTIVE] --out FILE.ini\n\n"
    "Searches the trade-off front of the 14 gains (pagmo2's NSGA-II, MOEA/D or NSPSO) over\n"
    "the objectives on the tune's training plants, and writes all.csv, front.csv, knee.ini,\n"
    "summary.json, config.ini, scenario.ini, front.png and report.html (these two unless --plot\n"
    "false) into the output folder. A candidate that violates the commanded-tilt (or\n"
    "saturation) constraint or fails a flight ranks behind every feasible one. SIGINT or\n"
    "SIGTERM stops it after the generation in flight with every file complete; --resume DIR\n"
    "then continues it. --pick writes a point of a front as a gains file for simulate and tune\n"
    "--gains.\n\n";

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

// What the run keeps in memory: the front so far (pagmo's sorting over front + each batch), the
// records of its members only, and the counts; all.csv holds the rest on disk.
struct FrontState {
  ParetoArchive archive;
  std::map<long, ParetoRecord> records;
  long feasible = 0, violating = 0, failed = 0;

  void add(const std::vector<ParetoRecord>& batch) {
    std::vector<FitnessVector> fitness;
    std::vector<long> ids;
    for (const ParetoRecord& r : batch) {
      fitness.push_back(r.point.fitness);
      ids.push_back(r.point.index);
      records.emplace(r.point.index, r);
      switch (feasibility(r.point.evaluation)) {
        case Feasibility::kFeasible:
          ++feasible;
          break;
        case Feasibility::kViolating:
          ++violating;
          break;
        case Feasibility::kFailed:
          ++failed;
          break;
      }
    }
    archive.add(fitness, ids);
    std::map<long, ParetoRecord> kept;
    for (const long id : archive.ids()) kept.emplace(id, records.at(id));
    records = std::move(kept);
  }

  // pagmo's hypervolume of the front up to `reference`; 0 while no point is feasible.
  double hypervolume(const FitnessVector& reference) const {
    return feasible > 0 ? quadtune::hypervolume(archive.fitness(), reference) : 0.0;
  }

  // The front's records in index order (feasible ones only when there are any: every feasible
  // point dominates every penalised one).
  std::vector<const ParetoRecord*> front() const {
    std::vector<const ParetoRecord*> out;
    for (const auto& [id, r] : records) out.push_back(&r);
    return out;
  }
};

}  // namespace

int run_pareto(const CommandContext& context) {
  install_stop_handlers();
  for (const std::string& a : context.args) {
    if (a == "--pick" || a.rfind("--pick=", 0) == 0) return run_pareto_pick(context);
  }
  const po::options_description cli = pareto_cli_options();
  po::options_description cli_all;
  cli_all.add(cli).add(tune_hidden_options());
  const po::options_description configurable = pareto_configurable_options();
  po::variables_map vm = parse_arguments(context.args, cli_all, configurable);
  if (vm.count("help")) {
    *context.out << kHelp << cli << '\n'
                 << pareto_pick_options() << '\n'
                 << configurable << '\n'
                 << trajectory_specs_help();
    return 0;
  }
  const bool resuming = vm.count("resume") != 0;
  if (resuming) {
    vm = parse_arguments(
        resume_arguments(vm, {"threads", "plot", "checkpoint-seconds", "test-interrupt-after"},
                         "pareto"),
        cli_all, configurable);
  }

  ParetoJob job = read_pareto_job(vm);
  const TuneJob& base = job.base;
  const SearchSpace space = make_search_space(base);
  prepare_output_folder(base.out);
  // Before anything is read or written there: a run still writing the folder refuses this one.
  const RunLock lock(folder_lock_path(base.out), base.out, "pareto", *context.err);
  if (!resuming)
    refuse_to_replace_a_run(base.out, vm["overwrite"].as<bool>(), kOutputFiles, "pareto");
  const std::string dir = base.out + "/";
  const std::string config = format_config(vm, configurable) + input_file_digests(vm);
  std::vector<std::string> header = {"quadtune pareto all evaluations",
                                     fmt::format("revision {}", kGitRevision)};
  for (const std::string& line :
       lines_of(format_config(vm, configurable, {"plot"}) + input_file_digests(vm))) {
    header.push_back("config " + line);
  }

  remove_stale_temporaries(base.out, kOutputFiles);
  ParetoLog log;
  if (resuming) {
    if (fs::exists(dir + "all.csv")) {
      try {
        log = read_pareto_log(dir + "all.csv", job.objectives, base.problem.weights,
                              base.flight.gains);
      } catch (const std::runtime_error& e) {
        throw std::runtime_error(fmt::format("cannot resume {}: {}; {}", quote(base.out), e.what(),
                                             start_afresh_advice("pareto", base.out)));
      }
      check_logged_options(log.comments, header, base.out, "all.csv", "pareto");
    }
    const long rows = static_cast<long>(log.rows.size());
    if (holds_complete_run(base.out, rows)) {
      fmt::print(*context.err,
                 "quadtune pareto: {} holds a complete run ({} evaluations): nothing to resume\n",
                 base.out, rows);
      return 0;
    }
    fmt::print(*context.err, "quadtune pareto: resuming {} from {} evaluations in all.csv\n",
               base.out, rows);
  } else {
    std::error_code ec;
    for (const char* file : {"summary.json", "front.csv", "knee.ini", "front.png", "report.html"}) {
      fs::remove(dir + file, ec);
    }
  }
  write_file_atomically(dir + "config.ini", "# quadtune pareto options\n" + config);
  po::options_description refly;
  refly.add(flight_options()).add(cost_options());
  write_file_atomically(dir + "scenario.ini",
                        "# flight options of this run: quadtune simulate --config scenario.ini\n" +
                            format_config(vm, refly, {"gains"}));
  const std::string all_header =
      pareto_header_row(job.objectives, false, base.flight.gains.controller);
  HistoryWriter all = log.rows.empty() ? HistoryWriter(dir + "all.csv", header, all_header)
                                       : HistoryWriter::continuing(
                                             dir + "all.csv", static_cast<long>(log.rows.size()));
  all.checkpoint();

  Evaluator evaluator(base.problem, base.threads);
  const auto start_time = std::chrono::steady_clock::now();
  const GainPoint published = gain_point(evaluator, job.objectives, published_gains(),
                                         evaluator.fly_batch({published_gains()}, -1), -1);
  std::vector<GainPoint> marks;
  for (std::size_t k = 0; k < job.mark_gains.size(); ++k) {
    // Indices below the published set's -1, so that per-candidate noise streams stay apart.
    const long index = -2 - static_cast<long>(k);
    marks.push_back(gain_point(evaluator, job.objectives, job.mark_gains[k],
                               evaluator.fly_batch({job.mark_gains[k]}, index), index));
  }
  const long reference_rollouts = evaluator.rollouts();
  const long scenarios = static_cast<long>(base.problem.scenarios.size());
  const long planned = planned_evaluations(job.search);

  FrontState state;  // Replayed rows join it as the replayed run reaches them.
  // pagmo's exact hypervolume is cheap for the fronts of up to four objectives seen here; beyond,
  // its cost grows fast, so only the final value is computed.
  const bool hypervolume_history = job.objectives.size() <= 4;
  std::vector<std::pair<long, double>> hv_history;  // (rollouts, hypervolume) per generation.
  int generation = 0;                               // Of the evaluations being made.
  int completed_generations = 0;
  long seen = static_cast<long>(log.rows.size());
  std::optional<MooResult> result;
  std::vector<ValidationSummary> validation;

  enum class State { kRunning, kInterrupted, kComplete };
  auto write_outputs = [&](State now) {
    all.checkpoint();
    const std::vector<const ParetoRecord*> front = state.front();
    std::vector<FitnessVector> front_fitness;
    for (const ParetoRecord* r : front) front_fitness.push_back(r->point.fitness);
    // front.csv: one row per point, validation figures once the run is complete.
    std::string table;
    for (const std::string& line : header) table += "# " + line + "\n";
    table += pareto_header_row(job.objectives, true, base.flight.gains.controller);
    for (std::size_t k = 0; k < front.size(); ++k) {
      table += pareto_row(*front[k], validation.empty() ? nullptr : &validation[k], true);
    }
    write_file_atomically(dir + "front.csv", table);
    std::optional<std::size_t> knee;
    if (!front.empty()) {
      knee = knee_index(front_fitness);
      const GainPoint& p = front[*knee]->point;
      std::vector<std::string> comments = {
          "quadtune pareto: the knee of the front (nearest the ideal point, objectives scaled to "
          "[0, 1] over the front)",
          fmt::format("front.csv index {}", p.index)};
      for (std::size_t i = 0; i < job.objectives.size(); ++i) {
        comments.push_back(fmt::format("{} {}", to_string(job.objectives[i]), p.values[i]));
      }
      write_file_atomically(dir + "knee.ini", format_gains_ini(p.evaluation.gains, comments));
    }
    const double wall =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start_time).count();
    const bool feasible_front = state.feasible > 0;
    JsonObject columns, reference;
    for (std::size_t i = 0; i < job.objectives.size(); ++i) {
      columns.add(to_string(job.objectives[i]), objective_column(job.objectives[i]));
      reference.add(to_string(job.objectives[i]), job.reference[i]);
    }
    JsonObject hv;
    std::string history = "[";
    for (std::size_t g = 0; g < hv_history.size(); ++g) {
      history += fmt::format("{}[{}, {}]", g ? ", " : "", hv_history[g].first,
                             json_number(hv_history[g].second));
    }
    hv.add("value", state.hypervolume(job.reference))
        .add_raw("reference_scales", reference.str(false))
        .add("space",
             "the fitness_ columns of front.csv: each objective over its cost scale; only points "
             "below the reference in every objective count");
    if (hypervolume_history) hv.add_raw("by_generation", history + "]");
    JsonObject s;
    s.add("status", now == State::kComplete      ? "complete"
                    : now == State::kInterrupted ? "interrupted"
                                                 : "running")
        .add("complete", now == State::kComplete)
        .add("algorithm", job.search.algorithm)
        .add("seed", job.search.seed)
        .add_raw("objectives", columns.str(false))
        .add("plant", base.flight.plant_name)
        .add("scenarios", scenarios)
        .add("aggregate", to_string(base.problem.aggregate))
        .add("population", job.search.population)
        .add("generations_planned", job.search.generations)
        .add("generations", completed_generations)
        .add("budget", job.budget_rollouts)
        .add("evaluations", all.rows())
        .add("rollouts", all.rows() * scenarios)
        .add("reference_rollouts", reference_rollouts)
        .add("threads", base.threads)
        .add("wall_time_s", wall)
        .add("front_points", static_cast<std::int64_t>(front.size()))
        .add("feasible_evaluations", state.feasible)
        .add("violating_evaluations", state.violating)
        .add("failed_evaluations", state.failed)
        .add("front_is_feasible", feasible_front)
        .add_raw("hypervolume", hv.str(false));
    auto reference_json = [&](const GainPoint& p) {
      JsonObject o;
      o.add_raw("objectives", objectives_json(job.objectives, p))
          .add_raw("fitness", numbers_json(p.fitness))
          .add("feasibility", to_string(feasibility(p.evaluation)))
          .add_raw("gains", gains_json(p.evaluation.gains));
      return o.str(false);
    };
    s.add_raw("published", reference_json(published));
    JsonObject marked;
    for (std::size_t k = 0; k < marks.size(); ++k) {
      marked.add_raw(job.mark_labels[k], reference_json(marks[k]));
    }
    s.add_raw("marks", marked.str(false));
    if (knee) {
      const GainPoint& p = front[*knee]->point;
      JsonObject k;
      k.add("index", static_cast<std::int64_t>(p.index))
          .add_raw("objectives", objectives_json(job.objectives, p))
          .add_raw("gains", gains_json(p.evaluation.gains));
      s.add_raw("knee", k.str(false));
    }
    if (now == State::kInterrupted) {
      s.add("stop_reason", "interrupted").add("signal", signal_name(stop_signal()));
    }
    s.add("refly", "quadtune simulate --config scenario.ini --gains knee.ini (in this folder)")
        .add("revision", kGitRevision);
    write_file_atomically(dir + "summary.json", s.str() + "\n");
  };

  // Every evaluation as it comes: its row, the front, a checkpoint when due, and the test hook.
  const double checkpoint_interval = base.checkpoint_seconds;
  auto last_checkpoint = std::chrono::steady_clock::now();
  auto sink = [&](const std::vector<GainPoint>& batch) {
    std::vector<ParetoRecord> records;
    for (const GainPoint& p : batch) {
      records.push_back({p, generation});
      all.add_row(pareto_row(records.back(), nullptr, false));
    }
    state.add(records);
    seen += static_cast<long>(batch.size());
    if (base.interrupt_after > 0 && seen >= base.interrupt_after &&
        seen - static_cast<long>(batch.size()) < base.interrupt_after) {
      ::raise(SIGINT);
    }
  };
  auto on_generation = [&](int done, const MooResult& now) {
    completed_generations = done;
    if (hypervolume_history)
      hv_history.emplace_back(now.evaluations * scenarios, state.hypervolume(job.reference));
    generation = done + 1;
    const auto t = std::chrono::steady_clock::now();
    const bool caught_up = now.evaluations >= static_cast<long>(log.rows.size());
    if (caught_up &&
        (std::chrono::duration<double>(t - last_checkpoint).count() >= checkpoint_interval ||
         all.rows_due())) {
      write_outputs(State::kRunning);
      last_checkpoint = t;
    }
    if (context.progress) {
      context.progress({now.evaluations, planned, std::numeric_limits<double>::quiet_NaN()});
    } else if (context.shows_progress_line()) {
      fmt::print(*context.err, "\r  generation {:>4}/{}  {:>6}/{} evaluations  front {:>4}   ",
                 done, job.search.generations, now.evaluations, planned, state.records.size());
    }
  };

  job.search.initial_points = {space.start_coordinates()};
  job.search.stop_requested = [] { return stop_signal() != 0; };
  for (const ParetoRecord& r : log.rows) job.search.replay.fitness.push_back(r.point.fitness);
  job.search.replay.matches = [&](long index, const Eigen::VectorXd& u) {
    return gains_difference(space.to_gains(u), log.rows[index].point.evaluation.gains).empty();
  };
  job.search.replay.on_replayed = [&](long first, long count) {
    state.add({log.rows.begin() + first, log.rows.begin() + first + count});
  };
  if (stop_signal() == 0) {
    try {
      result = run_moo(gain_fitness(evaluator, space, job.objectives, sink),
                       static_cast<int>(job.objectives.size()), space.unit_box(), job.search,
                       on_generation);
    } catch (const MooReplayMismatch& e) {
      throw std::runtime_error(fmt::format("cannot resume {}: {}; {}", quote(base.out), e.what(),
                                           start_afresh_advice("pareto", base.out)));
    }
    if (context.shows_progress_line()) fmt::print(*context.err, "\n");
  }
  const bool complete = result.has_value() && !result->stopped_early;
  if (complete && base.validation_plants > 0 && !state.records.empty()) {
    std::vector<Gains> sets;
    for (const ParetoRecord* r : state.front()) sets.push_back(r->point.evaluation.gains);
    validation = validate_gain_sets(base, sets, base.threads);
  }
  write_outputs(complete ? State::kComplete : State::kInterrupted);
  const FrontPlot plot = vm["plot"].as<bool>() ? draw_front_plot(base.out)
                                               : FrontPlot{false, "not drawn (--plot false)"};
  // The page, with front.png in it; optional as the picture is.
  std::string report_note;
  if (!vm["plot"].as<bool>()) {
    report_note = "not written (--plot false)";
  } else if (!complete || !fs::exists(dir + "knee.ini")) {
    report_note = "not written (the run is not complete)";
  } else {
    try {
      write_run_report(base.out);
    } catch (const std::exception& e) {
      report_note = fmt::format("not written ({})", e.what());
    }
  }

  // The report: what ran, the front's extent against the published set, the knee, the files.
  std::ostream& out = *context.out;
  fmt::print(out, "{} on {} ({} training plant{}): {} evaluations, {} rollouts{}\n",
             job.search.algorithm, flight_description(base.flight), scenarios,
             scenarios > 1 ? "s" : "", all.rows(), all.rows() * scenarios,
             complete ? "" : " (interrupted)");
  fmt::print(out, "evaluations: {} feasible, {} violating a constraint, {} failing a flight\n",
             state.feasible, state.violating, state.failed);
  const std::vector<const ParetoRecord*> front = state.front();
  fmt::print(out, "front: {} points{}\n", front.size(),
             state.feasible > 0 ? "" : " (none feasible: the least violating)");
  for (std::size_t i = 0; i < job.objectives.size() && !front.empty(); ++i) {
    double lo = front.front()->point.values[i], hi = lo;
    for (const ParetoRecord* r : front) {
      lo = std::min(lo, r->point.values[i]);
      hi = std::max(hi, r->point.values[i]);
    }
    fmt::print(out, "  {:<15} {:.4g} .. {:.4g}   (published {:.4g})\n",
               to_string(job.objectives[i]), lo, hi, published.values[i]);
  }
  if (!front.empty()) {
    std::vector<FitnessVector> fitness;
    for (const ParetoRecord* r : front) fitness.push_back(r->point.fitness);
    const GainPoint& knee = front[knee_index(fitness)]->point;
    std::vector<std::string> values;
    for (std::size_t i = 0; i < job.objectives.size(); ++i) {
      values.push_back(fmt::format("{} {:.4g}", to_string(job.objectives[i]), knee.values[i]));
    }
    fmt::print(out, "knee (evaluation {}): {}; {}knee.ini\n", knee.index, fmt::join(values, ", "),
               dir);
  }
  if (!plot.drawn) fmt::print(out, "front.png: {}\n", plot.note);
  if (!report_note.empty()) fmt::print(out, "report.html: {}\n", report_note);
  std::vector<std::string> written;
  for (const std::string& file : kOutputFiles) {
    if (fs::exists(dir + file)) written.push_back(dir + file);
  }
  fmt::print(out, "wrote {}\n", fmt::join(written, ", "));
  return report_stop_signal(*context.err, "pareto", complete, all.rows(), base.out);
}

}  // namespace quadtune
