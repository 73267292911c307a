#include "apps/quadtune/identify_job.h"

#include <filesystem>
#include <fstream>
#include <stdexcept>

#include <fmt/format.h>

#include "session/run_folder.h"
#include "io/usage_error.h"
#include "tuner/identify/flight_record.h"

namespace quadtune {

namespace {

constexpr const char* kDefaultFit = "mass,inertia,motor-time-constant,drag";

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

// Throws UsageError unless the outputs may be written: --out, and the page. A page named by
// --report is an output as --out is; the default one belongs to --out's file and an identify page
// there is replaced with it (a refused fit's page must not refuse the fit again with --force),
// any other file only with --overwrite.
void check_outputs(const po::variables_map& vm, const std::string& report_page) {
  if (vm.count("out")) {
    check_output_file("out", vm["out"].as<std::string>(), vm["overwrite"].as<bool>());
  }
  if (!report_page.empty() && (vm.count("report") || !is_identify_page(report_page))) {
    check_output_file("report", report_page, vm["overwrite"].as<bool>());
  }
}

// The start plant of --plant or --plant-file (default crazys); throws UsageError for both or for
// a plant without rigid-body dynamics.
PlantDescription read_start_plant(const po::variables_map& vm) {
  if (vm.count("plant") && vm.count("plant-file")) {
    throw UsageError("options 'plant' and 'plant-file' are both given: give a preset or a file");
  }
  PlantDescription start =
      vm.count("plant-file")
          ? read_plant_file(vm["plant-file"].as<std::string>())
          : plant_preset(vm.count("plant") ? vm["plant"].as<std::string>() : "crazys");
  if (start.dynamics != PlantKind::kCrazyS) {
    throw UsageError(fmt::format(
        "start plant {} has dynamics = design: identify fits the rigid-body plant (motor lag, "
        "rotor drag); start from a rigid-body plant",
        start.name));
  }
  return start;
}

// What to fit and how: --fit, the windows, the noise levels, the loss and the limits; throws
// UsageError for a --fit list that names no fittable parameter.
IdentifyOptions read_fit_options(const po::variables_map& vm) {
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
  return o;
}

// The trace's columns: --columns over the defaults; throws UsageError for a malformed map.
std::map<std::string, std::string> read_columns(const po::variables_map& vm) {
  std::map<std::string, std::string> columns = default_flight_columns();
  if (vm.count("columns")) {
    try {
      columns = parse_column_map(vm["columns"].as<std::string>());
    } catch (const std::invalid_argument& e) {
      throw UsageError(fmt::format("option 'columns' = {}: {}",
                                   quote(vm["columns"].as<std::string>()), e.what()));
    }
  }
  return columns;
}

}  // namespace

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

IdentifyJob read_identify_job(const po::variables_map& vm) {
  if (vm.count("trace") == 0) {
    throw UsageError("option 'trace' is required: the recorded flight, a CSV file");
  }
  IdentifyJob job;
  job.report_page = report_path(vm);
  check_outputs(vm, job.report_page);
  job.start = read_start_plant(vm);
  job.fit = vm["fit"].as<std::string>();
  job.options = read_fit_options(vm);
  job.columns = read_columns(vm);
  job.trace = vm["trace"].as<std::string>();
  job.out = vm.count("out") ? vm["out"].as<std::string>() : "";
  job.json = vm["json"].as<bool>();
  job.force = vm["force"].as<bool>();
  return job;
}

}  // namespace quadtune
