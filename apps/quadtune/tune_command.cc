// quadtune tune: search the gains, write history, best gains and a summary; --resume continues an
// interrupted run.
//
// Interrupts. SIGINT and SIGTERM only set a flag (session/stop_signal.h), polled between batches:
// the batch in flight finishes, then history.csv, best_gains.ini and summary.json are written
// (each atomically, the summary last, so a summary that says "complete" vouches for the others)
// and the command exits 128 + signal. A second signal changes nothing: the writes go on.
//
// Checkpoints. Every --checkpoint-seconds (5 s; 0: after every batch), and whenever 1 MiB of
// history rows is waiting (so that memory stays flat however fast the rollouts), the rows since
// the last checkpoint are appended to history.csv and best_gains.ini and summary.json are
// rewritten, each synced to the disk. The folder always holds complete files (history.csv's
// complete rows, io/tune_outputs.h), so a crash or a kill at any moment leaves the last
// checkpoint.
//
// Resume. `tune --resume DIR` is a deterministic replay: the options come from DIR/config.ini,
// the optimiser runs again from the start with the same seed, and the evaluations in
// DIR/history.csv answer its first requests (checked bit for bit, see TuneSettings::replay), so
// the run goes on exactly as the uninterrupted run would have, for every algorithm. It ends with
// the same history.csv, best_gains.ini, config.ini and scenario.ini, and a summary.json that
// differs only in wall_time_s and threads.
#include <chrono>
#include <cmath>
#include <optional>

#include <fmt/format.h>
#include <fmt/ostream.h>
#include <fmt/ranges.h>

#include "apps/quadtune/commands.h"
#include "io/cost_options.h"
#include "session/run_folder.h"
#include "apps/quadtune/run_report.h"
#include "session/run_session.h"
#include "session/stop_signal.h"
#include "io/structure_options.h"
#include "io/tune_job.h"
#include "io/tune_outputs.h"
#include "io/tune_preset.h"
#include "apps/quadtune/tune_recorder.h"
#include "apps/quadtune/tune_summary.h"
#include "sweep/tune_validation.h"
#include "io/usage_error.h"
#include "core/atomic_file.h"
#include "core/build_info.h"
#include "core/controller_structure.h"

namespace quadtune {

namespace {

const std::vector<std::string> kOutputFiles = {"history.csv",    "best_gains.ini", "summary.json",
                                               "config.ini",     "scenario.ini",   "validation.csv",
                                               "validation.ini", "report.html"};

// scenario.ini: the flight options and cost weights alone, so that simulate --config
// scenario.ini re-flies the nominal scenario (scenario 0) and prices it as the tune did, its
// tracking scale the one the tune gave it (with --tracking-scales reference, its reference
// flight's, in place of --tracking-scale).
std::string scenario_config(const po::variables_map& vm, const TuneJob& job) {
  po::options_description refly;
  refly.add(flight_options()).add(cost_options());
  std::string text = "# flight options of this tune: quadtune simulate --config scenario.ini\n";
  const std::string published = published_set_arguments(vm);
  if (!published.empty()) {
    // --gains published alone would fly the published gains in this run's law and structure; the
    // tune's published set is the seed's design, its law and structure included.
    text +=
        "# the tune's published set: quadtune simulate --config scenario.ini " + published + "\n";
  }
  if (job.problem.tracking_scales_m.empty()) return text + format_config(vm, refly, {"gains"});
  return text + format_config(vm, refly, {"gains", "tracking-scale"}) +
         "# scenario 0's tracking scale, its reference flight's RMS (tracking-scales = "
         "reference)\n" +
         fmt::format("tracking-scale = {}\n", job.problem.tracking_scales_m.front());
}

struct TuneCommandLine {
  po::variables_map vm;   // The run's options, the preset applied.
  bool resuming = false;  // --resume DIR: they are DIR/config.ini's.
};

// The run folder's files and the lines its config.ini and history.csv begin with. Options that do
// not change the result (--out, --threads) stay out of them, so that runs on any thread count, in
// any folder, resumed or not, write identical files.
RunFolderSpec tune_folder(const po::variables_map& vm, const std::string& out, bool resuming) {
  const po::options_description configurable = tune_configurable_options();
  const std::string config = format_config(vm, configurable) + input_file_digests(vm);
  return {.command = "tune",
          .out = out,
          .resuming = resuming,
          .overwrite = vm["overwrite"].as<bool>(),
          .output_files = kOutputFiles,
          .results = {"summary.json", "best_gains.ini", "validation.csv", "validation.ini",
                      "report.html"},
          .log_file = "history.csv",
          .log_noun = "its history",
          .config = config,
          .config_title = "# quadtune tune options",
          .log_header = run_log_header("quadtune tune history", config)};
}

// validation.csv, the held-out flights of the best and the published set, and validation.ini,
// the sweep that re-flies them.
void write_validation_files(const RunSession& session, const po::variables_map& vm,
                            const Validation& validation) {
  const std::vector<std::string> comments = {
      "quadtune tune validation: the best and the published gains on the held-out plants",
      fmt::format("revision {}", kGitRevision),
      "re-fly: quadtune sweep --config validation.ini --out check.csv (in this folder)"};
  write_file_atomically(session.path("validation.csv"), validation_csv(validation, comments));
  write_file_atomically(session.path("validation.ini"), validation_config(vm, validation));
}

// report.html, unless --plot false: "" once written, else why not (a page that cannot be drawn is
// a note, never the run's failure).
std::string write_report_page(const po::variables_map& vm, const std::string& out) {
  if (!vm["plot"].as<bool>()) return "not written (--plot false)";
  try {
    write_run_report(out);
    return "";
  } catch (const std::exception& e) {
    return fmt::format("not written ({})", e.what());
  }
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

// The search, its first requests answered by the `replayed` rows of an interrupted run; stops
// between batches once a signal has come.
TuneOutcome search(Evaluator& evaluator, const SearchSpace& space, TuneJob& job,
                   const std::vector<Evaluation>& replayed, TuneRecorder& recorder) {
  job.settings.stop_requested = [] { return stop_signal() != 0; };
  job.settings.replay = replayed;
  try {
    return run_tune(evaluator, space, job.settings, recorder);
  } catch (const ReplayMismatch& e) {
    throw std::runtime_error(fmt::format("cannot resume {}: {}; {}", quote(job.out), e.what(),
                                         start_afresh_advice("tune", job.out)));
  }
}

// The options of the run: the command line's, or with --resume DIR those of DIR/config.ini, the
// preset applied beneath them; nothing once --help has been printed.
std::optional<TuneCommandLine> read_command_line(const CommandContext& context) {
  const po::options_description cli = tune_cli_options();
  po::options_description cli_all;
  cli_all.add(cli).add(tune_hidden_options());
  const po::options_description configurable = tune_configurable_options();
  TuneCommandLine line;
  line.vm = parse_arguments(context.args, cli_all, configurable);
  if (line.vm.count("help")) {
    *context.out << kHelp << cli << '\n' << configurable << '\n' << trajectory_specs_help();
    return std::nullopt;
  }
  line.resuming = line.vm.count("resume") != 0;
  if (line.resuming) {
    const std::vector<std::string> args = resume_arguments(
        line.vm, {"threads", "plot", "checkpoint-seconds", "test-interrupt-after"}, "tune");
    line.vm = parse_arguments(args, cli_all, configurable);
  }
  apply_tune_preset(line.vm, configurable);
  return line;
}

// The files the run wrote, as its last line names them: best_gains.ini once something was
// evaluated, the validation once it was flown, the page once it was written.
std::vector<std::string> written_files(const RunSession& session, bool evaluated, bool validated,
                                       bool report_written) {
  std::vector<std::string> written;
  for (const std::string& file : kOutputFiles) {
    if (file == "best_gains.ini" && !evaluated) continue;
    if (file.rfind("validation.", 0) == 0 && !validated) continue;
    if (file == "report.html" && !report_written) continue;
    written.push_back(session.path(file));
  }
  return written;
}

}  // namespace

int tune_command(const CommandContext& context) {
  // First of all, so that no signal can cut a write short from here on.
  install_stop_handlers();
  std::optional<TuneCommandLine> command_line = read_command_line(context);
  if (!command_line) return 0;  // --help.
  const po::variables_map& vm = command_line->vm;
  const bool resuming = command_line->resuming;

  TuneJob job = read_job(vm);
  const SearchSpace space = make_search_space(job);
  const RunSession session(tune_folder(vm, job.out, resuming), *context.err);
  // What an interrupted run left: its history (complete, as every write is atomic).
  const HistoryLog log = session.read_log<HistoryLog>(
      [&](const std::string& path) { return read_history(path, job.flight.gains); });
  const long replayed = static_cast<long>(log.rows.size());
  if (session.holds_complete_run_already(replayed, {"best_gains.ini"})) return 0;
  HistoryWriter history =
      session.open_log(replayed, history_header_row(job.flight.gains.controller));

  set_reference_scales(job);
  write_file_atomically(session.path("scenario.ini"), scenario_config(vm, job));
  Evaluator evaluator(job.problem, job.threads);
  const auto start_time = std::chrono::steady_clock::now();
  const Evaluation published = evaluator.evaluate({published_gains()}, -1).front();
  const long reference_rollouts = evaluator.rollouts();
  const long planned =
      job.settings.budget_rollouts / static_cast<long>(job.problem.scenarios.size());

  TuneFiles files(session, history, job, space, published, reference_rollouts, start_time);
  TuneRecorder recorder(
      history, log.rows, planned, job,
      [&](const Evaluation& best) { files.write(RunState::kRunning, best); }, context);
  std::optional<TuneOutcome> outcome;
  if (stop_signal() == 0) {
    outcome = search(evaluator, space, job, log.rows, recorder);
    recorder.finish();
  }
  const bool complete = outcome.has_value() && !outcome->stopped_early;
  const Evaluation& best = recorder.best();
  if (complete && std::isfinite(best.cost)) {
    // The held-out validation, written before the summary that vouches for it.
    files.validation = run_validation(job, best.gains, job.threads);
    write_validation_files(session, vm, *files.validation);
  }
  if (complete) files.outcome = std::move(outcome);
  const RunState state = complete ? RunState::kComplete : RunState::kInterrupted;
  files.write(state, best);
  // The page, once the summary vouches for the files it is built from; optional, as front.png is
  // for pareto: any failure is a note, never the run's.
  const bool validated = complete && std::isfinite(best.cost);
  const std::string report_note = validated ? write_report_page(vm, job.out) : "";
  const bool report_written = validated && report_note.empty();

  std::ostream& out = *context.out;
  print_tune_result(out, files.figures(state, best));
  const std::vector<std::string> written = written_files(
      session, std::isfinite(best.cost), files.validation.has_value(), report_written);
  fmt::print(out, "wrote {}\n", fmt::join(written, ", "));
  if (!report_note.empty()) fmt::print(out, "report.html: {}\n", report_note);
  return report_stop_signal(*context.err, "tune", complete, history.rows(), job.out);
}

}  // namespace quadtune
