// quadtune tune: search the gains, write history, best gains and a summary; --resume continues an
// interrupted run.
//
// Interrupts. SIGINT and SIGTERM only set a flag (cli/stop_signal.h), polled between batches:
// the batch in flight finishes, then history.csv, best_gains.ini and summary.json are written
// (each atomically, the summary last, so a summary that says "complete" vouches for the others)
// and the command exits 128 + signal. A second signal changes nothing: the writes go on.
//
// Checkpoints. Every --checkpoint-seconds (5 s; 0: after every batch), and whenever 1 MiB of
// history rows is waiting (so that memory stays flat however fast the rollouts), the rows since
// the last checkpoint are appended to history.csv and best_gains.ini and summary.json are
// rewritten, each synced to the disk. The folder always holds complete files (history.csv's
// complete rows, cli/tune_outputs.h), so a crash or a kill at any moment leaves the last
// checkpoint.
//
// Resume. `tune --resume DIR` is a deterministic replay: the options come from DIR/config.ini,
// the optimiser runs again from the start with the same seed, and the evaluations in
// DIR/history.csv answer its first requests (checked bit for bit, see TuneSettings::replay), so
// the run goes on exactly as the uninterrupted run would have, for every algorithm. It ends with
// the same history.csv, best_gains.ini, config.ini and scenario.ini, and a summary.json that
// differs only in wall_time_s and threads.
#include <signal.h>

#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <optional>

#include <fmt/format.h>
#include <fmt/ostream.h>
#include <fmt/ranges.h>

#include "cli/commands.h"
#include "cli/cost_options.h"
#include "cli/json.h"
#include "cli/run_folder.h"
#include "cli/run_lock.h"
#include "cli/run_report.h"
#include "cli/stop_signal.h"
#include "cli/tune_job.h"
#include "cli/tune_outputs.h"
#include "cli/tune_preset.h"
#include "cli/tune_report.h"
#include "cli/tune_validation.h"
#include "cli/usage_error.h"
#include "core/atomic_file.h"
#include "core/build_info.h"
#include "core/controller_structure.h"

namespace quadtune {

namespace {

namespace fs = std::filesystem;

const std::vector<std::string> kOutputFiles = {"history.csv",    "best_gains.ini", "summary.json",
                                               "config.ini",     "scenario.ini",   "validation.csv",
                                               "validation.ini", "report.html"};

// Writes history rows as they come, checkpoints every few seconds once it is past the replayed
// part, reports progress (to the context's callback, or on a terminal), and keeps the best
// evaluation of the whole history.
class TuneRecorder : public TuneObserver {
 public:
  TuneRecorder(HistoryWriter& history, const std::vector<Evaluation>& replayed, long planned,
               const TuneJob& job, std::function<void()> checkpoint, const CommandContext& context)
      : history_(history),
        planned_(planned),
        checkpoint_interval_(job.checkpoint_seconds),
        interrupt_after_(job.interrupt_after),
        checkpoint_(std::move(checkpoint)),
        context_(context),
        interactive_(context.shows_progress_line()),
        start_(std::chrono::steady_clock::now()),
        last_checkpoint_(start_),
        last_progress_(start_) {
    // What the uninterrupted run had found after these rows (the first of equal costs).
    for (const Evaluation& e : replayed) {
      if (e.cost < best_.cost) best_ = e;
    }
  }

  void on_evaluation(long index, const Gains&, const Evaluation& e) override {
    if (index > history_.rows()) {
      throw std::logic_error(
          fmt::format("evaluation {} reported after {} rows", index, history_.rows()));
    }
    if (index == history_.rows()) history_.add(index, e);  // Replayed rows are there already.
    if (e.cost < best_.cost) best_ = e;
    seen_ = index + 1;
    if (interrupt_after_ > 0 && seen_ == interrupt_after_) ::raise(SIGINT);
  }

  void on_progress(long evaluations, const Evaluation&) override {
    const auto now = std::chrono::steady_clock::now();
    const bool caught_up = seen_ >= history_.rows();
    const bool due =
        std::chrono::duration<double>(now - last_checkpoint_).count() >= checkpoint_interval_ ||
        history_.rows_due();
    if (caught_up && due) {
      checkpoint_();
      last_checkpoint_ = now;
    }
    if (context_.progress) context_.progress({evaluations, planned_, best_.cost});
    if (interactive_ && now - last_progress_ > std::chrono::milliseconds(200)) {
      const double elapsed = std::chrono::duration<double>(now - start_).count();
      const double eta = evaluations > 0 ? elapsed * (planned_ - evaluations) / evaluations : 0.0;
      fmt::print(*context_.err, "\r  {:>6}/{} evaluations  best cost {:.5g}  ETA {:.0f} s   ",
                 evaluations, planned_, best_.cost, std::max(eta, 0.0));
      last_progress_ = now;
    }
  }

  const Evaluation& best() const { return best_; }

  void finish() const {
    if (interactive_) fmt::print(*context_.err, "\n");
  }

 private:
  HistoryWriter& history_;
  long planned_;
  double checkpoint_interval_;
  long interrupt_after_;
  std::function<void()> checkpoint_;
  const CommandContext& context_;
  Evaluation best_ = unevaluated();
  long seen_ = 0;
  bool interactive_;
  std::chrono::steady_clock::time_point start_, last_checkpoint_, last_progress_;
};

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

// scenario.ini: the flight options and cost weights alone, so that simulate --config
// scenario.ini re-flies the nominal scenario (scenario 0) and prices it as the tune did, its
// tracking scale the one the tune gave it (with --tracking-scales reference, its reference
// flight's, in place of --tracking-scale).
std::string scenario_config(const po::variables_map& vm, const TuneJob& job) {
  po::options_description refly;
  refly.add(flight_options()).add(cost_options());
  std::string text = "# flight options of this tune: quadtune simulate --config scenario.ini\n";
  if (!(job.flight.gains.structure == seed_structure())) {
    // --gains published here flies the published gains in this structure; the tune's published
    // set is the seed's design, its structure included.
    text +=
        "# the tune's published set: quadtune simulate --config scenario.ini --gains published "
        "--structure seed\n";
  }
  if (job.problem.tracking_scales_m.empty()) return text + format_config(vm, refly, {"gains"});
  return text + format_config(vm, refly, {"gains", "tracking-scale"}) +
         "# scenario 0's tracking scale, its reference flight's RMS (tracking-scales = "
         "reference)\n" +
         fmt::format("tracking-scale = {}\n", job.problem.tracking_scales_m.front());
}

const char* kHelp =
    "usage: quadtune tune [options]\n"
    "       quadtune tune --resume DIR [--threads N]\n\n"
    "Searches the 14 gains for the lowest cost over the training scenarios (by default the\n"
    "robust preset's twelve: the CrazyS plant, with and without a Crazyflie's sensor noise, the\n"
    "hardest corner of a wide perturbation box and perturbed plants flying trajectory\n"
    "families), flies the best and the published gains on held-out plants, held-out\n"
    "trajectories and a wider box (16 each), and writes history.csv, best_gains.ini, "
    "summary.json,\n"
    "config.ini, scenario.ini, validation.csv, validation.ini and report.html (a page with the\n"
    "figures and tables of the run, unless --plot false) into the output folder.\n"
    "SIGINT or SIGTERM stops it after the batch in flight with every file complete (exit 130\n"
    "or 143); --resume DIR then continues it and ends with the files of the uninterrupted run.\n\n";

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

}  // namespace

int run_tune(const CommandContext& context) {
  // First of all, so that no signal can cut a write short from here on.
  install_stop_handlers();
  const po::options_description cli = tune_cli_options();
  po::options_description cli_all;
  cli_all.add(cli).add(tune_hidden_options());
  const po::options_description configurable = tune_configurable_options();
  po::variables_map vm = parse_arguments(context.args, cli_all, configurable);
  if (vm.count("help")) {
    *context.out << kHelp << cli << '\n' << configurable << '\n' << trajectory_specs_help();
    return 0;
  }

  // --resume DIR: the options of the run are those of DIR/config.ini.
  const bool resuming = vm.count("resume") != 0;
  if (resuming) {
    const std::vector<std::string> args = resume_arguments(
        vm, {"threads", "plot", "checkpoint-seconds", "test-interrupt-after"}, "tune");
    vm = parse_arguments(args, cli_all, configurable);
  }
  apply_tune_preset(vm, configurable);

  TuneJob job = read_job(vm);
  const SearchSpace space = make_search_space(job);
  prepare_output_folder(job.out);
  // Before anything is read or written there: a run still writing the folder refuses this one.
  const RunLock lock(folder_lock_path(job.out), job.out, "tune", *context.err);
  if (!resuming) refuse_to_replace_a_run(job.out, vm["overwrite"].as<bool>(), kOutputFiles, "tune");
  const std::string dir = job.out + "/";
  // Options that do not change the result (--out, --threads) stay out of the files, so that runs
  // on any thread count, in any folder, resumed or not, write identical files.
  const std::string config = format_config(vm, configurable) + input_file_digests(vm);
  std::vector<std::string> header = {"quadtune tune history",
                                     fmt::format("revision {}", kGitRevision)};
  for (const std::string& line : lines_of(config)) header.push_back("config " + line);

  // What an interrupted run left: its history (complete, as every write is atomic).
  remove_stale_temporaries(job.out, kOutputFiles);
  HistoryLog log;
  if (resuming) {
    if (fs::exists(dir + "history.csv")) {
      try {
        log = read_history(dir + "history.csv", job.flight.gains);
      } catch (const std::runtime_error& e) {
        throw std::runtime_error(fmt::format("cannot resume {}: {}; {}", quote(job.out), e.what(),
                                             start_afresh_advice("tune", job.out)));
      }
      check_logged_options(log.comments, header, job.out, "history.csv", "tune");
    }
    const long rows = static_cast<long>(log.rows.size());
    if (holds_complete_run(job.out, rows) && fs::exists(dir + "best_gains.ini")) {
      fmt::print(*context.err,
                 "quadtune tune: {} holds a complete run ({} evaluations): nothing to resume\n",
                 job.out, rows);
      return 0;
    }
    fmt::print(*context.err, "quadtune tune: resuming {} from {} evaluations in its history\n",
               job.out, rows);
  }

  if (!resuming) {
    // A new run: what an earlier run left in the folder must not pass for this run's results.
    std::error_code ec;
    for (const char* file :
         {"summary.json", "best_gains.ini", "validation.csv", "validation.ini", "report.html"}) {
      fs::remove(dir + file, ec);
    }
  }
  write_file_atomically(dir + "config.ini", "# quadtune tune options\n" + config);
  HistoryWriter history =
      log.rows.empty()
          ? HistoryWriter(dir + "history.csv", header,
                          history_header_row(job.flight.gains.controller))
          : HistoryWriter::continuing(dir + "history.csv", static_cast<long>(log.rows.size()));
  history.checkpoint();  // A new history exists from the start, rows or not.

  set_reference_scales(job);
  write_file_atomically(dir + "scenario.ini", scenario_config(vm, job));
  Evaluator evaluator(job.problem, job.threads);
  const auto start_time = std::chrono::steady_clock::now();
  const Evaluation published = evaluator.evaluate({published_gains()}, -1).front();
  const long reference_rollouts = evaluator.rollouts();
  const long scenarios = static_cast<long>(job.problem.scenarios.size());
  const long planned = job.settings.budget_rollouts / scenarios;

  enum class State { kRunning, kInterrupted, kComplete };
  std::optional<TuneOutcome> outcome;
  std::optional<Validation> validation;
  const TuneRecorder* recorder_ptr = nullptr;
  auto write_outputs = [&](State state) {
    history.checkpoint();
    const Evaluation& best = recorder_ptr ? recorder_ptr->best() : unevaluated();
    if (std::isfinite(best.cost)) {
      write_file_atomically(dir + "best_gains.ini",
                            format_gains_ini(best.gains, {"quadtune tune: best gains",
                                                          fmt::format("cost {}", best.cost)}));
    }
    const double wall =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start_time).count();
    const char* status = state == State::kComplete      ? "complete"
                         : state == State::kInterrupted ? "interrupted"
                                                        : "running";
    JsonObject s;
    s.add("status", status)
        .add("complete", state == State::kComplete)
        .add("algorithm", job.settings.algorithm)
        .add("seed", job.settings.seed)
        .add("plant", job.flight.plant_name)
        .add("scenarios", scenarios)
        .add("aggregate", to_string(job.problem.aggregate))
        .add("budget", job.settings.budget_rollouts)
        .add("rollouts", history.rows() * scenarios)
        .add("evaluations", history.rows())
        .add("reference_rollouts", reference_rollouts)
        .add("threads", job.threads)
        .add("wall_time_s", wall)
        .add("best_cost", best.cost)
        .add("published_cost", published.cost)
        .add("improvement", 1.0 - best.cost / published.cost)
        .add_raw("best", evaluation_json(best))
        .add_raw("published", evaluation_json(published))
        .add_raw("best_gains", gains_json(best.gains))
        .add("start_gains", job.flight.gains_source)
        .add("structure", describe(job.flight.gains.structure))
        .add_raw("training", training_json(job))
        .add("searched", fmt::format("{}", fmt::join(space.coordinate_names(), ",")));
    if (state == State::kComplete) {
      s.add("stop_reason", to_string(outcome->search.stop_reason))
          .add("optimizer_detail", outcome->search.detail);
      if (outcome->refine) {
        s.add_raw("refine", refine_json(*outcome, job.settings.refine_algorithm));
      }
      if (outcome->polish) s.add_raw("polish", polish_json(*outcome->polish));
      if (validation) s.add_raw("validation", validation_json(*validation));
    } else if (state == State::kInterrupted) {
      s.add("stop_reason", "interrupted").add("signal", signal_name(stop_signal()));
    }
    s.add("refly",
          "quadtune simulate --config scenario.ini --gains best_gains.ini (in this folder)")
        .add("revision", kGitRevision);
    // Last: a summary that says "complete" vouches for the files above.
    write_file_atomically(dir + "summary.json", s.str() + "\n");
  };
  // A file that cannot be written (a full disk) ends the run; the message says what the folder
  // still holds and how to go on from it.
  auto write_or_explain = [&](State state) {
    try {
      write_outputs(state);
    } catch (const std::runtime_error& e) {
      throw std::runtime_error(fmt::format(
          "{}; {} holds the run's last checkpoint: continue it with quadtune tune --resume {} "
          "once the cause is gone",
          e.what(), job.out, job.out));
    }
  };

  TuneRecorder recorder(
      history, log.rows, planned, job, [&] { write_or_explain(State::kRunning); }, context);
  recorder_ptr = &recorder;
  if (stop_signal() == 0) {
    job.settings.stop_requested = [] { return stop_signal() != 0; };
    job.settings.replay = log.rows;
    try {
      outcome = run_tune(evaluator, space, job.settings, recorder);
    } catch (const ReplayMismatch& e) {
      throw std::runtime_error(fmt::format("cannot resume {}: {}; {}", quote(job.out), e.what(),
                                           start_afresh_advice("tune", job.out)));
    }
    recorder.finish();
  }
  const bool complete = outcome.has_value() && !outcome->stopped_early;
  const Evaluation& best = recorder.best();
  if (complete && std::isfinite(best.cost)) {
    // The held-out validation, written before the summary that vouches for it.
    validation = run_validation(job, best.gains, job.threads);
    std::vector<std::string> comments = {
        "quadtune tune validation: the best and the published gains on the held-out plants",
        fmt::format("revision {}", kGitRevision),
        "re-fly: quadtune sweep --config validation.ini --out check.csv (in this folder)"};
    write_file_atomically(dir + "validation.csv", validation_csv(*validation, comments));
    write_file_atomically(dir + "validation.ini", validation_config(vm, *validation));
  }
  write_or_explain(complete ? State::kComplete : State::kInterrupted);
  // The page, once the summary vouches for the files it is built from; optional, as front.png is
  // for pareto: any failure is a note, never the run's.
  bool report_written = false;
  std::string report_note;
  if (complete && std::isfinite(best.cost)) {
    if (!vm["plot"].as<bool>()) {
      report_note = "not written (--plot false)";
    } else {
      try {
        write_run_report(job.out);
        report_written = true;
      } catch (const std::exception& e) {
        report_note = fmt::format("not written ({})", e.what());
      }
    }
  }

  std::ostream& out = *context.out;
  fmt::print(out, "{} on {} ({} scenario{}): {} evaluations, {} rollouts{}\n",
             job.settings.algorithm, flight_description(job.flight), scenarios,
             scenarios > 1 ? "s" : "", history.rows(), history.rows() * scenarios,
             complete ? "" : " (interrupted)");
  fmt::print(out,
             "best cost {:.5g} on the training plants (tracking {:.4g}, heading {:.4g}, "
             "saturation {:.4g}, chattering {:.4g}, nominal saturation budget {:.4g}, constraint "
             "{:.4g}, failure {:.4g})\n",
             best.cost, best.terms.tracking, best.terms.heading, best.terms.saturation,
             best.terms.chattering, best.nominal_excess, best.terms.constraint, best.terms.failure);
  fmt::print(out, "{}\n", published_comparison_line(best, published, static_cast<int>(scenarios)));
  if (complete) {
    const OptimizerResult& search = outcome->search;
    fmt::print(out, "search stopped: {} after {} of {} rollouts\n", stop_description(search),
               search.evaluations * scenarios, job.settings.budget_rollouts);
    if (outcome->refine) {
      fmt::print(out, "refined by {} from the search's best: {} after {} rollouts\n",
                 job.settings.refine_algorithm, stop_description(*outcome->refine),
                 outcome->refine->evaluations * scenarios);
    }
  }
  if (complete && outcome->polish) fmt::print(out, "{}\n", polish_summary_line(*outcome->polish));
  if (std::isfinite(best.cost)) {
    fmt::print(out, "{}",
               tune_report(best, published, static_cast<int>(scenarios),
                           validation ? &*validation : nullptr, flight_description(job.flight)));
  }
  std::vector<std::string> written;
  for (const std::string& file : kOutputFiles) {
    // best_gains.ini once something was evaluated, the validation once it was flown.
    if (file == "best_gains.ini" && !std::isfinite(best.cost)) continue;
    if (file.rfind("validation.", 0) == 0 && !validation) continue;
    if (file == "report.html" && !report_written) continue;
    written.push_back(dir + file);
  }
  fmt::print(out, "wrote {}\n", fmt::join(written, ", "));
  if (!report_note.empty()) fmt::print(out, "report.html: {}\n", report_note);
  return report_stop_signal(*context.err, "tune", complete, history.rows(), job.out);
}

}  // namespace quadtune
