// quadtune simulate: one flight, its status and metrics as a table or as JSON.
#include <filesystem>
#include <iostream>
#include <optional>
#include <stdexcept>

#include <fmt/format.h>
#include <fmt/ostream.h>

#include "apps/quadtune/commands.h"
#include "io/cost_options.h"
#include "io/flight_json.h"
#include "io/flight_options.h"
#include "io/json.h"
#include "io/plant_file.h"
#include "session/run_folder.h"
#include "session/run_lock.h"
#include "session/stop_signal.h"
#include "io/usage_error.h"
#include "core/atomic_file.h"
#include "core/build_info.h"
#include "sim/trace_csv.h"
#include "tuner/evaluator.h"

namespace quadtune {

namespace {

po::options_description simulate_cli_options() {
  po::options_description d("simulate");
  // clang-format off
  d.add_options()
    ("help,h", "show this help")
    ("config", text_list(), "INI file with any flight option (repeatable; a key in one file only)")
    ("trace", text(), "write a per-control-step CSV trace to this file")
    ("overwrite", switch_value(false), "replace the --trace file if it exists (else refused)")
    ("json", "print one JSON object instead of a table");
  // clang-format on
  return d;
}

// "kp 40, kd 1, k1 15, ..., b4 1": the 14 gains flown (and a law's own after them), each in its
// shortest round-trip form.
std::string gains_text(const Gains& gains) {
  std::string text;
  if (gains.controller != ControllerKind::kSeed) {
    text = fmt::format("controller {}: ", to_string(gains.controller));
  }
  const auto names = gain_names(gains.controller);
  const auto values = gain_values(gains);
  for (std::size_t i = 0; i < names.size(); ++i) {
    text += fmt::format("{}{} {}", i == 0 ? "" : ", ", names[i], values[i]);
  }
  return text;
}

void print_table(std::ostream& out, const FlightSetup& setup, const RolloutResult& r,
                 const Evaluation& e) {
  const Metrics& m = r.metrics;
  const CostTerms& cost = e.terms;
  fmt::print(out, "plant {}, gains {}, seed {}\n", setup.plant_name, setup.gains_source,
             setup.scenario.seed);
  fmt::print(out, "gains flown       {}\n", gains_text(setup.gains));
  fmt::print(out, "status            {} ({})\n", to_string(r.status),
             describe(r, setup.options.limits));
  fmt::print(out, "flown             {:.3f} of {:.3f} s\n", m.flown_time_s, r.flight_duration_s);
  fmt::print(out, "position error    rms {:.4g} m, max {:.4g} m\n", m.rms_position_error_m,
             m.max_position_error_m);
  fmt::print(out, "  per axis rms    x {:.4g} m, y {:.4g} m, z {:.4g} m\n", m.rms_axis_error_m.x(),
             m.rms_axis_error_m.y(), m.rms_axis_error_m.z());
  fmt::print(out, "attitude error    rms {:.4g} rad, yaw {:.4g} rad\n", m.rms_attitude_error_rad,
             m.rms_yaw_error_rad);
  fmt::print(out, "saturation        {:.2f} % of control steps\n", 100.0 * m.saturation_fraction);
  fmt::print(out, "rotor speed       peak {:.1f} rad/s, final hold {:.1f} rad/s (limit {:.0f})\n",
             m.peak_rotor_speed_rad_s, m.final_rotor_speed_rad_s,
             setup.model.max_rotor_speed_rad_s);
  fmt::print(out, "chattering        {:.4g} rad/s^2 (rotor command variation per second)\n",
             m.chattering_rad_s2);
  fmt::print(out, "control effort    {:.4g} rad/s (rms command deviation from hover)\n",
             m.control_effort_rad_s);
  fmt::print(
      out,
      "commanded tilt    p99 {:.1f} deg, max {:.1f} deg; {:.2f} % of steps above the {:.0f} deg "
      "limit (0.5 % allowed), {:.2f} % above the {:.0f} deg peak\n",
      m.commanded_tilt_p99_deg, m.commanded_tilt_max_deg,
      100.0 * m.commanded_tilt_over_limit_fraction,
      setup.options.max_commanded_tilt_rad * 57.29577951308232,
      100.0 * m.commanded_tilt_over_peak_fraction,
      setup.options.max_commanded_tilt_peak_rad * 57.29577951308232);
  fmt::print(out,
             "heading error     max {:.1f} deg; {:.2f} % of steps above the {:.0f} deg limit "
             "(0.5 % allowed)\n",
             m.max_yaw_error_rad * 57.29577951308232, 100.0 * m.yaw_error_over_limit_fraction,
             setup.options.max_heading_error_rad * 57.29577951308232);
  fmt::print(out,
             "cost              {:.5g} (tracking {:.4g}, heading {:.4g}, saturation {:.4g}, "
             "chattering {:.4g}, nominal saturation budget {:.4g}, constraint {:.4g}, failure "
             "{:.4g})\n",
             e.cost, cost.tracking, cost.heading, cost.saturation, cost.chattering,
             e.nominal_excess, cost.constraint, cost.failure);
}

// Passes rows on until SIGINT or SIGTERM, then ends the flight by throwing: the trace, not yet
// committed, is dropped and the previous file (if any) stays.
class InterruptibleTrace : public TraceSink {
 public:
  struct Interrupted {};
  explicit InterruptibleTrace(TraceSink& sink) : sink_(sink) {}
  void record(const TraceRow& row) override {
    if (stop_signal() != 0) throw Interrupted{};
    sink_.record(row);
  }

 private:
  TraceSink& sink_;
};

}  // namespace

int simulate_command(const CommandContext& context) {
  const po::options_description cli = simulate_cli_options();
  po::options_description flight;
  flight.add(flight_options()).add(cost_options());
  const po::variables_map vm = parse_arguments(context.args, cli, flight);
  if (vm.count("help")) {
    *context.out << "usage: quadtune simulate [options]\n\nFlies the seed's controller once.\n\n"
                 << cli << '\n'
                 << flight << '\n'
                 << trajectory_specs_help();
    return 0;
  }
  const FlightSetup setup = read_flight_setup(vm);
  const CostWeights weights = read_cost_weights(vm);
  const RolloutInputs inputs{setup.model,   setup.gains,  *setup.trajectory,  setup.scenario,
                             setup.options, setup.crazys, setup.plant_vehicle};

  RolloutResult result;
  if (vm.count("trace")) {
    const std::string path = vm["trace"].as<std::string>();
    constexpr const char* kAllowed = "must be a file name in a writable folder";
    check_output_file("trace", path, vm["overwrite"].as<bool>());
    install_stop_handlers();
    // Opened before the flight, so that an unwritable place is a usage error, not lost work.
    std::optional<AtomicFile> file;
    try {
      file.emplace(path);
    } catch (const std::runtime_error& e) {
      throw UsageError(fmt::format("option 'trace' = {}: {}; {}", quote(path), e.what(), kAllowed));
    }
    CsvTraceWriter writer(
        file->stream(),
        {fmt::format("quadtune trace: {}", recorded_command("simulate", context.args, {"--trace"})),
         fmt::format("plant {}, gains {}, seed {}", setup.plant_name, setup.gains_source,
                     setup.scenario.seed),
         fmt::format("gains flown {}", gains_text(setup.gains)),
         fmt::format("revision {}", kGitRevision)});
    InterruptibleTrace sink(writer);
    try {
      result = fly(inputs, &sink);
    } catch (const InterruptibleTrace::Interrupted&) {
      file.reset();  // Removes the temporary file.
      fmt::print(*context.err, "quadtune simulate: stopped by {}; {} was not written\n",
                 signal_name(stop_signal()), path);
      return 128 + stop_signal();
    }
    refuse_a_folder_in_use(path);  // A run that took the folder during the flight.
    file->commit();
  } else {
    result = fly(inputs);
  }

  // The flight is the nominal plant as configured, tune's scenario 0: priced as tune prices it,
  // its saturation budget (--nominal-saturation-limit) included.
  const Evaluation cost = judge(setup.gains, {&result, 1}, weights, Aggregate::kMean, 1.0);
  if (vm.count("json")) {
    *context.out << flight_json(setup, result, cost) << '\n';
  } else {
    print_table(*context.out, setup, result, cost);
  }
  return 0;
}

}  // namespace quadtune
