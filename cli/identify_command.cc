// quadtune identify: fit plant parameters to a recorded flight (tuner/identify/identification.h)
// and write the identified plant as a plant file.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <optional>
#include <stdexcept>

#include <fmt/format.h>
#include <fmt/ostream.h>

#include "cli/commands.h"
#include "cli/identify_report.h"
#include "cli/json.h"
#include "cli/option_parsing.h"
#include "cli/plant_file.h"
#include "cli/run_folder.h"
#include "cli/run_lock.h"
#include "cli/usage_error.h"
#include "core/atomic_file.h"
#include "core/build_info.h"
#include "tuner/identify/identification.h"

namespace quadtune {

namespace {

constexpr const char* kDefaultFit = "mass,inertia,motor-time-constant,drag";

po::options_description identify_options() {
  const IdentifyOptions d;
  po::options_description o("Identify");
  // clang-format off
  o.add_options()
    ("trace", text(), "the recorded flight, CSV (quadtune simulate --trace writes one); required")
    ("fit", text()->default_value(kDefaultFit),
     "parameters to fit: plant file keys (mass, inertia-xx, ..., rotor-height) or the groups "
     "inertia, motor-time-constant, drag, rolling-moment")
    ("out", text(), "write the identified plant here (a plant file: the start plant with the "
     "fitted values)")
    ("overwrite", switch_value(false), "replace the --out file if it exists (else refused)")
    ("plant", one_of(plant_preset_names()),
     "start plant preset (default crazys): the fit's start point and every value not fitted")
    ("plant-file", text(), "start plant file instead of a preset")
    ("columns", text(), "column map QUANTITY=COLUMN,... over the trace's names (time, x, y, z, "
     "vx, vy, vz, roll, pitch, yaw, roll_rate, pitch_rate, yaw_rate, w1..w4, w_cmd1..w_cmd4)")
    ("horizon", integer(1, 10000)->default_value(d.horizon), "samples per prediction window")
    ("stride", integer(0, 10000)->default_value(d.stride),
     "samples between window starts (0: horizon + 1, windows share no sample; a smaller stride "
     "counts samples twice and understates the standard deviations)")
    ("min-height", number(Range::at_least(0.0))->default_value(d.min_height_m),
     "windows lower than this above the lowest sample are on the ground and left out (m)")
    ("sigma-position", number(Range::above(0.0))->default_value(d.sigma_position_m),
     "assumed position noise level (m); the second solve weighs by the measured one")
    ("sigma-velocity", number(Range::above(0.0))->default_value(d.sigma_velocity_m_s),
     "velocity noise level (m/s)")
    ("sigma-attitude", number(Range::above(0.0))->default_value(d.sigma_attitude_rad),
     "attitude noise level (rad)")
    ("sigma-rate", number(Range::above(0.0))->default_value(d.sigma_rate_rad_s),
     "angular rate noise level (rad/s)")
    ("sigma-rotor-speed", number(Range::above(0.0))->default_value(d.sigma_rotor_speed_rad_s),
     "rotor speed noise level (rad/s)")
    ("loss", one_of({"huber", "cauchy", "none"})->default_value("huber"),
     "robust loss on each window's residual")
    ("loss-scale", number(Range::above(0.0))->default_value(d.loss_scale),
     "where the loss leaves the quadratic (a residual block's RMS, in noise levels)")
    ("max-iterations", integer(1, 10000)->default_value(d.max_iterations),
     "Levenberg-Marquardt iterations at most")
    ("max-memory", number(Range::above(0.0))->default_value(d.max_memory_mb),
     "refuse, before it starts, a fit estimated to need more memory than this (MB): about 10 kB "
     "per sample in the windows at the default horizon and stride, 0.7 GB for a 70 s record at "
     "1 kHz")
    ("report", text(), "write the fit's page here (HTML: the record, each window's prediction "
     "error with the start and the fitted plant, the parameters, the residuals against the "
     "record's noise); default: --out's name with .html in place of .ini (an identify page there "
     "is replaced), none without --out; 'none': no page")
    ("json", switch_value(), "print the report as one JSON object")
    ("force", switch_value(false), "write --out although the fit does not match the record "
     "(residuals far above the record's noise, a value outside its physical range)");
  // clang-format on
  return o;
}

std::string report_text(const IdentifyReport& r, const std::string& source,
                        const std::string& plant_name) {
  std::string out;
  auto line = [&](const std::string& s) { out += s + "\n"; };
  const char* drive = !r.used_commands ? "the recorded rotor speeds"
                      : r.used_speeds  ? "the rotor commands through the motor lag"
                                       : "the rotor commands through the motor lag (no speeds "
                                         "recorded: from the commands' history)";
  line(fmt::format(
      "quadtune identify: {}, {} samples, {} windows in the air ({} on the ground left out{}), "
      "each start state a shooting node of {} unknowns, driven by {}",
      source, r.samples, r.windows, r.skipped_windows,
      r.windows_without_history > 0
          ? fmt::format(", {} before the motor history", r.windows_without_history)
          : "",
      r.node_size, drive));
  line(fmt::format("start plant {}; Ceres: {} iterations, {}; cost {:.6g} -> {:.6g}", plant_name,
                   r.iterations, r.termination, r.initial_cost, r.final_cost));
  line(fmt::format("{:<28} {:>14} {:>14} {:>12} {:>9}", "parameter", "start", "fitted", "std dev",
                   "rel"));
  for (const FittedParameter& p : r.parameters) {
    line(fmt::format("{:<28} {:>14.6g} {:>14.6g} {:>12.3g} {:>8.3g}%{}", p.key, p.start, p.value,
                     p.std_dev, 100.0 * p.std_dev / std::abs(p.value),
                     p.identifiable ? "" : "  (not identifiable)"));
  }
  std::string rms;
  for (int i = 0; i < IdentifyReport::kStates; ++i) {
    if (std::isnan(r.residual_rms[i])) continue;
    rms += fmt::format("{}{} {:.3g}", rms.empty() ? "" : ", ", IdentifyReport::state_names()[i],
                       r.residual_rms[i]);
  }
  line("residual RMS per state: " + rms);
  line(fmt::format(
      "noise levels weighed by (measured): position {:.3g} m, velocity {:.3g} m/s, attitude "
      "{:.3g} rad, body rate {:.3g} rad/s, rotor speed {:.3g} rad/s",
      r.noise_levels[0], r.noise_levels[1], r.noise_levels[2], r.noise_levels[3],
      r.noise_levels[4]));
  if (r.unidentifiable.empty()) {
    line("identifiable: every fitted parameter");
  } else {
    for (const std::string& s : r.unidentifiable) line("not identifiable from this flight: " + s);
  }
  if (!r.covariance_ok) line("no standard deviations: the flight does not identify every one");
  line(fmt::format(
      "residuals over the noise the record shows: position {:.3g}, velocity {:.3g}, attitude "
      "{:.3g}, body rate {:.3g}{}",
      r.residual_to_record_noise[0], r.residual_to_record_noise[1], r.residual_to_record_noise[2],
      r.residual_to_record_noise[3],
      std::isnan(r.residual_to_record_noise[4])
          ? ""
          : fmt::format(", rotor speed {:.3g}", r.residual_to_record_noise[4])));
  for (const std::string& s : r.mismatch) line("model mismatch: " + s);
  return out;
}

std::string report_json(const IdentifyReport& r, const std::string& source,
                        const std::string& plant_name) {
  JsonObject j;
  j.add("trace", source)
      .add("start_plant", plant_name)
      .add("samples", r.samples)
      .add("windows", r.windows)
      .add("skipped_windows", r.skipped_windows)
      .add("windows_without_history", r.windows_without_history)
      .add("node_size", r.node_size)
      .add("used_commands", r.used_commands)
      .add("used_speeds", r.used_speeds)
      .add("iterations", r.iterations)
      .add("termination", r.termination)
      .add("converged", r.converged)
      .add("initial_cost", r.initial_cost)
      .add("final_cost", r.final_cost)
      .add("covariance_ok", r.covariance_ok)
      .add("revision", kGitRevision);
  JsonObject parameters;
  for (const FittedParameter& p : r.parameters) {
    JsonObject one;
    one.add("start", p.start)
        .add("value", p.value)
        .add("std_dev", p.std_dev)
        .add("identifiable", p.identifiable);
    parameters.add_raw(p.key, one.str(false));
  }
  j.add_raw("parameters", parameters.str());
  JsonObject rms;
  for (int i = 0; i < IdentifyReport::kStates; ++i) {
    if (!std::isnan(r.residual_rms[i]))
      rms.add(IdentifyReport::state_names()[i], r.residual_rms[i]);
  }
  j.add_raw("residual_rms", rms.str(false));
  JsonObject noise;
  const char* groups[] = {"position_m", "velocity_m_s", "attitude_rad", "rate_rad_s",
                          "rotor_speed_rad_s"};
  for (int g = 0; g < 5; ++g) noise.add(groups[g], r.noise_levels[g]);
  j.add_raw("noise_levels", noise.str(false));
  std::string list = "[";
  for (std::size_t i = 0; i < r.unidentifiable.size(); ++i) {
    list += (i ? ", " : "") + json_quote(r.unidentifiable[i]);
  }
  j.add_raw("unidentifiable", list + "]");
  JsonObject record_noise, ratio;
  for (int g = 0; g < 5; ++g) {
    record_noise.add(groups[g], r.record_noise_levels[g]);
    ratio.add(groups[g], r.residual_to_record_noise[g]);
  }
  j.add_raw("record_noise_levels", record_noise.str(false));
  j.add_raw("residual_to_record_noise", ratio.str(false));
  std::string mismatch = "[";
  for (std::size_t i = 0; i < r.mismatch.size(); ++i) {
    mismatch += (i ? ", " : "") + json_quote(r.mismatch[i]);
  }
  j.add_raw("mismatch", mismatch + "]");
  return j.str() + "\n";
}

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

// Writes the identified plant file: the start plant with the fitted values, and comments that
// say where they came from.
void write_identified_plant(AtomicFile& file, const std::string& out, const IdentifyReport& report,
                            const PlantDescription& start, const FlightRecord& record,
                            const po::variables_map& vm) {
  PlantDescription identified = start;
  identified.vehicle = report.plant.vehicle;
  identified.crazys = report.plant.crazys;
  std::vector<std::string> comments = {
      fmt::format("quadtune identify: {} from {} (start plant {})", vm["fit"].as<std::string>(),
                  record.source, start.name),
      fmt::format("revision {}", kGitRevision)};
  for (const FittedParameter& p : report.parameters) {
    comments.push_back(fmt::format("{} = {} +- {} (start {}){}", p.key, p.value, p.std_dev, p.start,
                                   p.identifiable ? "" : ", not identifiable"));
  }
  for (const std::string& m : report.mismatch) {
    comments.push_back("written with --force despite a model mismatch: " + m);
  }
  refuse_a_folder_in_use(out);  // A run that took the folder during the fit.
  file.stream() << format_plant_ini(identified, comments);
  file.commit();
}

// Whether `path` is a page identify wrote (its heading near the start), so that the default page
// may replace it.
bool is_identify_page(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::string head(8192, '\0');
  in.read(head.data(), static_cast<std::streamsize>(head.size()));
  head.resize(static_cast<std::size_t>(in.gcount()));
  return head.find("<h1>quadtune identify: ") != std::string::npos;
}

// The page's --report path: the option's, --out's with .html, or none.
std::string report_path(const po::variables_map& vm) {
  if (vm.count("report")) {
    const std::string path = vm["report"].as<std::string>();
    return path == "none" ? "" : path;
  }
  if (!vm.count("out")) return "";
  const std::string out = vm["out"].as<std::string>();
  const std::string page = std::filesystem::path(out).replace_extension(".html").string();
  return page == out ? out + ".html" : page;  // An --out named *.html keeps its own name.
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
  if (vm.count("trace") == 0) {
    throw UsageError("option 'trace' is required: the recorded flight, a CSV file");
  }
  if (vm.count("out")) {
    check_output_file("out", vm["out"].as<std::string>(), vm["overwrite"].as<bool>());
  }
  // A page named by --report is an output as --out is; the default one belongs to --out's file
  // and an identify page there is replaced with it (a refused fit's page must not refuse the fit
  // again with --force), any other file only with --overwrite.
  const std::string report_page = report_path(vm);
  if (!report_page.empty() && (vm.count("report") || !is_identify_page(report_page))) {
    check_output_file("report", report_page, vm["overwrite"].as<bool>());
  }
  if (vm.count("plant") && vm.count("plant-file")) {
    throw UsageError("options 'plant' and 'plant-file' are both given: give a preset or a file");
  }
  const PlantDescription start =
      vm.count("plant-file")
          ? read_plant_file(vm["plant-file"].as<std::string>())
          : plant_preset(vm.count("plant") ? vm["plant"].as<std::string>() : "crazys");
  if (start.dynamics != PlantKind::kCrazyS) {
    throw UsageError(fmt::format(
        "start plant {} has dynamics = design: identify fits the rigid-body plant (motor lag, "
        "rotor drag); start from a rigid-body plant",
        start.name));
  }
  IdentifyOptions o;
  try {
    o.fit = parse_fit_list(vm["fit"].as<std::string>());
  } catch (const std::invalid_argument& e) {
    throw UsageError(
        fmt::format("option 'fit' = {}: {}", quote(vm["fit"].as<std::string>()), e.what()));
  }
  o.horizon = vm["horizon"].as<int>();
  o.stride = vm["stride"].as<int>();
  o.min_height_m = vm["min-height"].as<double>();
  o.sigma_position_m = vm["sigma-position"].as<double>();
  o.sigma_velocity_m_s = vm["sigma-velocity"].as<double>();
  o.sigma_attitude_rad = vm["sigma-attitude"].as<double>();
  o.sigma_rate_rad_s = vm["sigma-rate"].as<double>();
  o.sigma_rotor_speed_rad_s = vm["sigma-rotor-speed"].as<double>();
  const std::string loss = vm["loss"].as<std::string>();
  o.loss = loss == "none"     ? IdentifyLoss::kNone
           : loss == "cauchy" ? IdentifyLoss::kCauchy
                              : IdentifyLoss::kHuber;
  o.loss_scale = vm["loss-scale"].as<double>();
  o.max_iterations = vm["max-iterations"].as<int>();
  o.max_memory_mb = vm["max-memory"].as<double>();

  std::map<std::string, std::string> columns = default_flight_columns();
  if (vm.count("columns")) {
    try {
      columns = parse_column_map(vm["columns"].as<std::string>());
    } catch (const std::invalid_argument& e) {
      throw UsageError(fmt::format("option 'columns' = {}: {}",
                                   quote(vm["columns"].as<std::string>()), e.what()));
    }
  }
  const std::string path = vm["trace"].as<std::string>();
  // Opened before the fit, so that a place the plant file cannot be written is a usage error now,
  // not a finished fit lost.
  const std::string out = vm.count("out") ? vm["out"].as<std::string>() : "";
  std::optional<AtomicFile> plant_file;
  if (!out.empty()) {
    try {
      plant_file.emplace(out);
    } catch (const std::runtime_error& e) {
      throw UsageError(fmt::format(
          "option 'out' = {}: {}; must be a file name in a writable folder", quote(out), e.what()));
    }
  }
  FlightRecord record;
  IdentifyReport report;
  try {
    record = read_flight_record(path, columns);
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
    report = identify_plant(record, PlantParams{start.vehicle, start.crazys}, o);
  } catch (const std::invalid_argument& e) {
    throw UsageError(e.what());  // The record cannot answer what was asked: the input's fault.
  }

  // The report first: whatever happens to the plant file, the fit is on stdout.
  const bool json = vm["json"].as<bool>();
  const std::string fit_json = report_json(report, record.source, start.name);
  *context.out << (json ? fit_json : report_text(report, record.source, start.name));
  context.out->flush();
  // A plant that does not explain the record, or could not be a vehicle, would pass for the
  // vehicle's in every tune that flies it.
  const bool refused = plant_file && !report.mismatch.empty() && !vm["force"].as<bool>();
  const std::string refusal =
      refused ? fmt::format(
                    "{} not written: the fitted plant does not match the record ({}{}); the fit "
                    "is printed above, and --force writes it anyway",
                    out, report.mismatch.front(),
                    report.mismatch.size() > 1
                        ? fmt::format(", and {} more", report.mismatch.size() - 1)
                        : "")
              : "";
  if (plant_file && !refused) write_identified_plant(*plant_file, out, report, start, record, vm);
  if (!report_page.empty()) {
    IdentifyPage page;
    page.fit_json = fit_json;
    page.plant_file_note = !plant_file ? "" : refused ? refusal : "written: " + out;
    page.made_by = "cd " + shell_quote(std::filesystem::current_path().string()) + " && " +
                   context.command_line;
    page.commands = next_commands(out, plant_file && !refused);
    try {
      write_identify_report(report_page, report, record, page);
      if (!json) fmt::print(*context.out, "report: {}\n", report_page);
    } catch (const std::exception& e) {
      // Optional, as tune's report.html is: the fit and the plant file stand without it.
      fmt::print(*context.err, "report {}: not written ({})\n", report_page, e.what());
    }
  }
  if (refused) throw std::runtime_error(refusal);
  if (plant_file && !json) fmt::print(*context.out, "plant file: {}\n", out);
  return 0;
}

}  // namespace quadtune
