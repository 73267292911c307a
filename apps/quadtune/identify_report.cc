#include "apps/quadtune/identify_report.h"

#include <array>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include <fmt/format.h>

#include "io/json.h"
#include "apps/quadtune/python_script.h"
#include "session/run_folder.h"
#include "apps/quadtune/run_report.h"
#include "core/atomic_file.h"
#include "core/build_info.h"

namespace quadtune {

namespace {

// The record as the fit read it, in the page script's columns (NaN where not recorded).
std::string record_csv(const FlightRecord& record) {
  std::string out =
      "time_s,x_m,y_m,z_m,roll_rad,pitch_rad,yaw_rad,w1_rad_s,w2_rad_s,w3_rad_s,w4_rad_s,"
      "w_cmd1_rad_s,w_cmd2_rad_s,w_cmd3_rad_s,w_cmd4_rad_s\n";
  for (const FlightSample& s : record.samples) {
    out += fmt::format("{},{},{},{},{},{},{}", s.time_s, s.position_m.x(), s.position_m.y(),
                       s.position_m.z(), s.euler_rad.x(), s.euler_rad.y(), s.euler_rad.z());
    for (int i = 0; i < 4; ++i) out += fmt::format(",{}", s.rotor_speed_rad_s[i]);
    for (int i = 0; i < 4; ++i) out += fmt::format(",{}", s.rotor_command_rad_s[i]);
    out += '\n';
  }
  return out;
}

// Each window's prediction error by channel group, start plant and fitted plant.
std::string windows_csv(const IdentifyReport& report) {
  constexpr std::array<const char*, 5> kGroups = {"position_m", "velocity_m_s", "attitude_rad",
                                                  "rate_rad_s", "rotor_speed_rad_s"};
  std::string out = "time_s";
  for (const char* which : {"start", "fitted"}) {
    for (const char* group : kGroups) out += fmt::format(",{}_{}", which, group);
  }
  out += '\n';
  for (const IdentifyReport::WindowError& w : report.window_errors) {
    out += fmt::format("{}", w.time_s);
    for (const double e : w.start) out += fmt::format(",{}", e);
    for (const double e : w.fitted) out += fmt::format(",{}", e);
    out += '\n';
  }
  return out;
}

}  // namespace

std::string identify_report_text(const IdentifyReport& r, const std::string& source,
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

std::string identify_report_json(const IdentifyReport& r, const std::string& source,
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

std::size_t write_identify_report(const std::string& path, const IdentifyReport& report,
                                  const FlightRecord& record, const IdentifyPage& page) {
  const ScratchFolder scratch;
  const std::string at = scratch.path() + "/";
  write_file_atomically(at + "fit.json", page.fit_json);
  write_file_atomically(at + "record.csv", record_csv(record));
  write_file_atomically(at + "windows.csv", windows_csv(report));
  std::vector<std::string> args = {"--fit",
                                   at + "fit.json",
                                   "--record",
                                   at + "record.csv",
                                   "--windows",
                                   at + "windows.csv",
                                   "--out",
                                   at + "report.html",
                                   "--mismatch-ratio",
                                   fmt::format("{}", IdentifyReport::kMismatchRatio)};
  if (!page.made_by.empty()) args.insert(args.end(), {"--made-by", page.made_by});
  if (!page.plant_file_note.empty())
    args.insert(args.end(), {"--plant-file", page.plant_file_note});
  for (const auto& [label, command] : page.commands) {
    args.insert(args.end(), {"--command", label + "=" + command});
  }
  const ScriptRun script =
      run_embedded_script({"identify_report.py", identify_report_script()}, scratch.path(), args,
                          {{"report_page.py", report_page_script()}});
  if (script.exit_code != 0) throw std::runtime_error(script.failure());
  const std::string html = read_text(at + "report.html");
  if (html.empty()) {
    throw std::runtime_error(fmt::format("{} wrote no page", python_interpreter()));
  }
  write_file_atomically(path, html);
  return html.size();
}

}  // namespace quadtune
