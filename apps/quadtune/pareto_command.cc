// quadtune pareto: the trade-off front of the gains on pagmo2's multi-objective algorithms, and
// `pareto --pick DIR` choosing a point of it.
//
// The run mirrors tune's (apps/quadtune/tune_command.cc) and opens its folder as tune does
// (session/run_session.h): config.ini, all.csv and scenario.ini first, all.csv growing by whole rows,
// and front.csv, knee.ini and summary.json rewritten at every checkpoint (apps/quadtune/pareto_run.h: every
// --checkpoint-seconds, between generations), the summary last so that one saying "complete"
// vouches for the others. SIGINT and SIGTERM stop the run after the generation in flight with
// every file complete (exit 128 + signal).
//
// Resume. `pareto --resume DIR` is a deterministic replay, as tune's: the options come from
// DIR/config.ini, pagmo's algorithm runs again from the start with the same seeds, and the rows of
// DIR/all.csv answer its first requests (the gains each point maps to checked bit for bit against
// the row's, the row's fitness returned), so the run goes on exactly as the uninterrupted run
// would have and ends with the same all.csv, front.csv and knee.ini.
#include <chrono>
#include <filesystem>
#include <optional>

#include <fmt/format.h>
#include <fmt/ostream.h>
#include <fmt/ranges.h>

#include "apps/quadtune/commands.h"
#include "io/cost_options.h"
#include "apps/quadtune/front_plot.h"
#include "apps/quadtune/pareto_job.h"
#include "apps/quadtune/pareto_outputs.h"
#include "apps/quadtune/pareto_pick.h"
#include "apps/quadtune/pareto_run.h"
#include "session/run_folder.h"
#include "apps/quadtune/run_report.h"
#include "session/run_session.h"
#include "session/stop_signal.h"
#include "io/tune_outputs.h"
#include "io/usage_error.h"
#include "core/atomic_file.h"
#include "core/build_info.h"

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

struct ParetoCommandLine {
  po::variables_map vm;
  bool resuming = false;  // --resume DIR: the options are DIR/config.ini's.
};

// The options of the run: the command line's, or with --resume DIR those of DIR/config.ini;
// nothing once --help has been printed.
std::optional<ParetoCommandLine> read_command_line(const CommandContext& context) {
  ParetoCommandLine line;
  line.vm = read_pareto_arguments(context.args);
  if (line.vm.count("help")) {
    *context.out << kHelp << pareto_cli_options() << '\n'
                 << pareto_pick_options() << '\n'
                 << pareto_configurable_options() << '\n'
                 << trajectory_specs_help();
    return std::nullopt;
  }
  line.resuming = line.vm.count("resume") != 0;
  if (line.resuming) {
    line.vm = read_pareto_arguments(resume_arguments(
        line.vm, {"threads", "plot", "checkpoint-seconds", "test-interrupt-after"}, "pareto"));
  }
  return line;
}

// The run folder's files and the lines its config.ini and all.csv begin with (all.csv's without
// --plot, which changes no row).
RunFolderSpec pareto_folder(const po::variables_map& vm, const std::string& out, bool resuming) {
  const po::options_description configurable = pareto_configurable_options();
  const std::string digests = input_file_digests(vm);
  return {.command = "pareto",
          .out = out,
          .resuming = resuming,
          .overwrite = vm["overwrite"].as<bool>(),
          .output_files = kOutputFiles,
          .results = {"summary.json", "front.csv", "knee.ini", "front.png", "report.html"},
          .log_file = "all.csv",
          .log_noun = "all.csv",
          .config = format_config(vm, configurable) + digests,
          .config_title = "# quadtune pareto options",
          .log_header = run_log_header("quadtune pareto all evaluations",
                                       format_config(vm, configurable, {"plot"}) + digests)};
}

// The published set and the --mark sets flown on the training plants, before the search.
ParetoReferences fly_references(Evaluator& evaluator, const ParetoJob& job) {
  ParetoReferences r;
  r.published = gain_point(evaluator, job.objectives, published_gains(),
                           evaluator.fly_batch({published_gains()}, -1), -1);
  for (std::size_t k = 0; k < job.mark_gains.size(); ++k) {
    // Indices below the published set's -1, so that per-candidate noise streams stay apart.
    const long index = -2 - static_cast<long>(k);
    r.marks.push_back(gain_point(evaluator, job.objectives, job.mark_gains[k],
                                 evaluator.fly_batch({job.mark_gains[k]}, index), index));
  }
  r.rollouts = evaluator.rollouts();
  return r;
}

// The search, its first requests answered by the log's rows; stops between generations once a
// signal has come.
MooResult search(Evaluator& evaluator, const SearchSpace& space, ParetoJob& job,
                 const ParetoLog& log, ParetoRun& run) {
  job.search.stop_requested = [] { return stop_signal() != 0; };
  for (const ParetoRecord& r : log.rows) job.search.replay.fitness.push_back(r.point.fitness);
  job.search.replay.matches = [&](long index, const Eigen::VectorXd& u) {
    return gains_difference(space.to_gains(u), log.rows[index].point.evaluation.gains).empty();
  };
  job.search.replay.on_replayed = [&](long first, long count) { run.add_replayed(first, count); };
  try {
    return run_gain_search(
        evaluator, space, job.objectives, job.search,
        [&](const std::vector<ParetoRecord>& batch) { run.add_batch(batch); },
        [&](int done, const MooResult& now) { run.end_generation(done, now); });
  } catch (const MooReplayMismatch& e) {
    throw std::runtime_error(fmt::format("cannot resume {}: {}; {}", quote(job.base.out), e.what(),
                                         start_afresh_advice("pareto", job.base.out)));
  }
}

// report.html with front.png in it, unless --plot false: "" once written, else why not (optional,
// as the picture is).
std::string write_report_page(const po::variables_map& vm, const RunSession& session,
                              bool complete) {
  if (!vm["plot"].as<bool>()) return "not written (--plot false)";
  if (!complete || !fs::exists(session.path("knee.ini"))) {
    return "not written (the run is not complete)";
  }
  try {
    write_run_report(session.spec().out);
    return "";
  } catch (const std::exception& e) {
    return fmt::format("not written ({})", e.what());
  }
}

}  // namespace

int pareto_command(const CommandContext& context) {
  install_stop_handlers();
  for (const std::string& a : context.args) {
    if (a == "--pick" || a.rfind("--pick=", 0) == 0) return pareto_pick_command(context);
  }
  std::optional<ParetoCommandLine> command_line = read_command_line(context);
  if (!command_line) return 0;  // --help.
  const po::variables_map& vm = command_line->vm;

  ParetoJob job = read_pareto_job(vm);
  const TuneJob& base = job.base;
  const SearchSpace space = make_search_space(base);
  const RunSession session(pareto_folder(vm, base.out, command_line->resuming), *context.err);
  const ParetoLog log = session.read_log<ParetoLog>([&](const std::string& path) {
    return read_pareto_log(path, job.objectives, base.problem.weights, base.flight.gains);
  });
  const long replayed = static_cast<long>(log.rows.size());
  if (session.holds_complete_run_already(replayed, {})) return 0;
  HistoryWriter all = session.open_log(
      replayed, pareto_header_row(job.objectives, false, base.flight.gains.controller));
  po::options_description refly;
  refly.add(flight_options()).add(cost_options());
  const std::string published = published_set_arguments(vm);
  write_file_atomically(
      session.path("scenario.ini"),
      "# flight options of this run: quadtune simulate --config scenario.ini\n" +
          (published.empty() ? ""
                             : "# the run's published set: quadtune simulate --config "
                               "scenario.ini " +
                                   published + "\n") +
          format_config(vm, refly, {"gains"}));

  Evaluator evaluator(base.problem, base.threads);
  const auto start_time = std::chrono::steady_clock::now();
  ParetoRun run(session, all, job, session.spec().log_header, log, fly_references(evaluator, job),
                start_time, context);
  std::optional<MooResult> result;
  if (stop_signal() == 0) {
    result = search(evaluator, space, job, log, run);
    if (context.shows_progress_line()) fmt::print(*context.err, "\n");
  }
  const bool complete = result.has_value() && !result->stopped_early;
  if (complete && base.validation_plants > 0 && !run.state().records.empty()) run.validate_front();
  run.write(complete ? RunState::kComplete : RunState::kInterrupted);
  const FrontPlot plot = vm["plot"].as<bool>() ? draw_front_plot(base.out)
                                               : FrontPlot{false, "not drawn (--plot false)"};
  const std::string report_note = write_report_page(vm, session, complete);

  std::ostream& out = *context.out;
  run.print_result(out, complete);
  if (!plot.drawn) fmt::print(out, "front.png: {}\n", plot.note);
  if (!report_note.empty()) fmt::print(out, "report.html: {}\n", report_note);
  std::vector<std::string> written;
  for (const std::string& file : kOutputFiles) {
    if (fs::exists(session.path(file))) written.push_back(session.path(file));
  }
  fmt::print(out, "wrote {}\n", fmt::join(written, ", "));
  return report_stop_signal(*context.err, "pareto", complete, all.rows(), base.out);
}

}  // namespace quadtune
