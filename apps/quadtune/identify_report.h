// The report of an identify fit, in three forms: the text identify prints, one JSON object
// (--json, and the page's data) and the page.
//
// The page is one self-contained HTML file (figures inline, no network) that a person opens in a
// browser. It shows what was fitted and how the fit ended, the model mismatches and what the
// flight cannot identify, the record (path, altitude and attitude, rotor speeds and commands),
// each window's prediction error with the start plant and with the fitted one, the parameters
// with their standard deviations, the residuals against the noise the record shows, and the
// commands that go on from the fit; drawn by scripts/identify_report.py (apps/quadtune/python_script.h)
// with matplotlib.
#pragma once

#include <cstddef>
#include <string>
#include <utility>
#include <vector>

#include "tuner/identify/flight_record.h"
#include "tuner/identify/identification.h"

namespace quadtune {

// The script's text.
const char* identify_report_script();

// `report`, the fit of the record read from `source` starting at the plant named `plant_name`:
// as lines of text, and as one JSON object (with a final newline) that the page reads too.
std::string identify_report_text(const IdentifyReport& report, const std::string& source,
                                 const std::string& plant_name);
std::string identify_report_json(const IdentifyReport& report, const std::string& source,
                                 const std::string& plant_name);

struct IdentifyPage {
  std::string fit_json;         // The fit as `identify --json` prints it.
  std::string made_by;          // The command that made the fit, from anywhere.
  std::string plant_file_note;  // What became of --out ("" without one).
  std::vector<std::pair<std::string, std::string>> commands;  // Label, command.
};

// Writes `path` (atomically) for `report`, the fit of `record`, and returns its size in bytes.
// Throws std::runtime_error when the page cannot be built (matplotlib missing, the script
// failed, `path` not writable), naming the cause.
std::size_t write_identify_report(const std::string& path, const IdentifyReport& report,
                                  const FlightRecord& record, const IdentifyPage& page);

}  // namespace quadtune
