#include "cli/identify_report.h"

#include <array>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include <fmt/format.h>

#include "cli/python_script.h"
#include "cli/run_folder.h"
#include "cli/run_report.h"
#include "core/atomic_file.h"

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
