// quadtune identify: fit plant parameters to a recorded flight (tuner/identify/identification.h)
// and write the identified plant as a plant file.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <optional>
#include <stdexcept>

#include <fmt/format.h>
#include <fmt/ostream.h>

#include "apps/quadtune/commands.h"
#include "apps/quadtune/identify_job.h"
#include "apps/quadtune/identify_report.h"
#include "io/option_parsing.h"
#include "io/plant_file.h"
#include "session/run_folder.h"
#include "session/run_lock.h"
#include "io/usage_error.h"
#include "core/atomic_file.h"
#include "core/build_info.h"
#include "tuner/identify/identification.h"

namespace quadtune {

namespace {

// The progress line of a fit on a terminal, as tune's: the solve and its iteration, the cost, the
// time an iteration takes and the time left in the solve. Where the cost's relative fall shrinks
// from one iteration to the next (a record with noise, near its optimum), it shrinks about
// geometrically, and the iterations left until it is below the convergence test are the logarithm
// of their ratio; elsewhere (a noise-free record's cost falls by orders of magnitude to its end)
// only the iterations left at most are known.
class FitProgressLine {
 public:
  explicit FitProgressLine(std::ostream& err) : err_(err) {}
  ~FitProgressLine() {
    if (shown_) fmt::print(err_, "\n");
  }
  FitProgressLine(const FitProgressLine&) = delete;
  FitProgressLine& operator=(const FitProgressLine&) = delete;

  void show(const IdentifyProgress& p) {
    const auto now = std::chrono::steady_clock::now();
    if (p.solve != solve_) {
      solve_ = p.solve;
      start_ = now;
      previous_decrease_ = 0.0;
    }
    if (p.iteration == 0) {  // The start point's cost: nothing to time yet.
      fmt::print(err_, "\r  solve {} of 2, starting at cost {:.4g}{:40}", p.solve, p.cost, "");
      err_.flush();
      shown_ = true;
      return;
    }
    const double per_iteration = std::chrono::duration<double>(now - start_).count() / p.iteration;
    const double most = p.max_iterations - p.iteration;
    const double d = p.relative_decrease, ratio = d / previous_decrease_;
    std::string eta = fmt::format("ETA at most {:.0f} s", most * per_iteration);
    if (d > 0.0 && d < 0.1 && previous_decrease_ > 0.0 && ratio < 0.5) {
      const double left =
          std::clamp(std::ceil(std::log(p.converged_below / d) / std::log(ratio)), 1.0, most);
      eta = fmt::format("ETA {:.2g} s", left * per_iteration);
    }
    if (d > 0.0) previous_decrease_ = d;
    fmt::print(err_,
               "\r  solve {} of 2, iteration {} (at most {}), cost {:.4g}, {:.2g} s an "
               "iteration, {} for this solve     ",
               p.solve, p.iteration, p.max_iterations, p.cost, per_iteration, eta);
    err_.flush();
    shown_ = true;
  }

 private:
  std::ostream& err_;
  int solve_ = 0;
  std::chrono::steady_clock::time_point start_;
  double previous_decrease_ = 0.0;
  bool shown_ = false;
};

// The record as read and the fit of it.
struct IdentifyFit {
  FlightRecord record;
  IdentifyReport report;
};

// Reads `job`'s record and fits it, showing the progress on `context`'s terminal or reporting it
// to its callback. Throws UsageError when the record cannot answer what was asked (the input's
// fault), and what the fit throws otherwise.
IdentifyFit fit_record(const CommandContext& context, const IdentifyJob& job) {
  IdentifyFit fit;
  IdentifyOptions o = job.options;
  try {
    fit.record = read_flight_record(job.trace, job.columns);
    std::optional<FitProgressLine> line;
    if (context.shows_progress_line()) {
      line.emplace(*context.err);
      o.progress = [&](const IdentifyProgress& p) { line->show(p); };
    } else if (context.progress) {
      o.progress = [&](const IdentifyProgress& p) {
        context.progress(
            {(p.solve - 1) * p.max_iterations + p.iteration, 2 * p.max_iterations, p.cost});
      };
    }
    fit.report = identify_plant(fit.record, PlantParams{job.start.vehicle, job.start.crazys}, o);
  } catch (const std::invalid_argument& e) {
    throw UsageError(e.what());
  }
  return fit;
}

// Writes the identified plant file: the start plant with the fitted values, and comments that
// say where they came from.
void write_identified_plant(AtomicFile& file, const IdentifyJob& job, const IdentifyFit& fit) {
  const IdentifyReport& report = fit.report;
  const PlantDescription& start = job.start;
  PlantDescription identified = start;
  identified.vehicle = report.plant.vehicle;
  identified.crazys = report.plant.crazys;
  std::vector<std::string> comments = {fmt::format("quadtune identify: {} from {} (start plant {})",
                                                   job.fit, fit.record.source, start.name),
                                       fmt::format("revision {}", kGitRevision)};
  for (const FittedParameter& p : report.parameters) {
    comments.push_back(fmt::format("{} = {} +- {} (start {}){}", p.key, p.value, p.std_dev, p.start,
                                   p.identifiable ? "" : ", not identifiable"));
  }
  for (const std::string& m : report.mismatch) {
    comments.push_back("written with --force despite a model mismatch: " + m);
  }
  refuse_a_folder_in_use(job.out);  // A run that took the folder during the fit.
  file.stream() << format_plant_ini(identified, comments);
  file.commit();
}

// Why `out` is not written when the fit does not match the record: the first mismatch and how
// many more, and how to write it anyway.
std::string refusal_message(const std::string& out, const IdentifyReport& report) {
  return fmt::format(
      "{} not written: the fitted plant does not match the record ({}{}); the fit is printed "
      "above, and --force writes it anyway",
      out, report.mismatch.front(),
      report.mismatch.size() > 1 ? fmt::format(", and {} more", report.mismatch.size() - 1) : "");
}

// The commands that go on from the fit, each from anywhere: with the plant file written, the
// published set flown on it and a tune for it.
std::vector<std::pair<std::string, std::string>> next_commands(const std::string& out,
                                                               bool plant_written) {
  namespace fs = std::filesystem;
  std::vector<std::pair<std::string, std::string>> commands;
  if (plant_written) {
    const std::string plant = shell_quote(fs::absolute(out).lexically_normal().string());
    commands.push_back({"The published set flown on the identified plant",
                        "quadtune simulate --plant-file " + plant});
    commands.push_back({"A tune for the identified plant",
                        "quadtune tune --plant-file " + plant + " --out runs/identified"});
  }
  return commands;
}

// Writes the fit's page to job.report_page, saying what became of the plant file
// (`plant_file_note`); a page that cannot be written is a note on `context.err`, since the fit
// and the plant file stand without it, as tune's report.html is optional.
void write_page(const CommandContext& context, const IdentifyJob& job, const IdentifyFit& fit,
                const std::string& fit_json, const std::string& plant_file_note,
                bool plant_written) {
  IdentifyPage page;
  page.fit_json = fit_json;
  page.plant_file_note = plant_file_note;
  page.made_by =
      "cd " + shell_quote(std::filesystem::current_path().string()) + " && " + context.command_line;
  page.commands = next_commands(job.out, plant_written);
  try {
    write_identify_report(job.report_page, fit.report, fit.record, page);
    if (!job.json) fmt::print(*context.out, "report: {}\n", job.report_page);
  } catch (const std::exception& e) {
    fmt::print(*context.err, "report {}: not written ({})\n", job.report_page, e.what());
  }
}

}  // namespace

int identify_command(const CommandContext& context) {
  po::options_description cli("Options");
  cli.add_options()("help", "this help");
  const po::options_description options = identify_options();
  const po::variables_map vm = parse_arguments(context.args, cli, options);
  if (vm.count("help")) {
    *context.out << "usage: quadtune identify --trace FLIGHT.csv [--fit LIST] [--out PLANT.ini]\n\n"
                    "Fits plant parameters to a recorded flight (Ceres, multiple shooting over\n"
                    "short windows, robust loss) and writes the identified plant file.\n\n"
                 << cli << '\n'
                 << options << '\n';
    return 0;
  }
  const IdentifyJob job = read_identify_job(vm);
  // Opened before the fit, so that a place the plant file cannot be written is a usage error now,
  // not a finished fit lost.
  std::optional<AtomicFile> plant_file;
  if (!job.out.empty()) {
    try {
      plant_file.emplace(job.out);
    } catch (const std::runtime_error& e) {
      throw UsageError(
          fmt::format("option 'out' = {}: {}; must be a file name in a writable folder",
                      quote(job.out), e.what()));
    }
  }
  const IdentifyFit fit = fit_record(context, job);

  // The report first: whatever happens to the plant file, the fit is on stdout.
  const std::string fit_json = identify_report_json(fit.report, fit.record.source, job.start.name);
  *context.out << (job.json ? fit_json
                            : identify_report_text(fit.report, fit.record.source, job.start.name));
  context.out->flush();
  // A plant that does not explain the record, or could not be a vehicle, would pass for the
  // vehicle's in every tune that flies it.
  const bool refused = plant_file && !fit.report.mismatch.empty() && !job.force;
  const std::string refusal = refused ? refusal_message(job.out, fit.report) : "";
  if (plant_file && !refused) write_identified_plant(*plant_file, job, fit);
  if (!job.report_page.empty()) {
    write_page(context, job, fit, fit_json,
               !plant_file ? ""
               : refused   ? refusal
                           : "written: " + job.out,
               plant_file && !refused);
  }
  if (refused) throw std::runtime_error(refusal);
  if (plant_file && !job.json) fmt::print(*context.out, "plant file: {}\n", job.out);
  return 0;
}

}  // namespace quadtune
