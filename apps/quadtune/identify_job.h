// The options of `quadtune identify` and the fit they ask for, checked before the record is read.
#pragma once

#include <map>
#include <string>

#include "io/option_parsing.h"
#include "io/plant_file.h"
#include "tuner/identify/identification.h"

namespace quadtune {

// --trace, --fit, --out, --plant, ..., --json, --force: every option but --help.
po::options_description identify_options();

struct IdentifyJob {
  std::string trace;                           // The recorded flight (--trace).
  std::map<std::string, std::string> columns;  // Quantity -> the trace's column (--columns).
  PlantDescription start;                      // The fit's start plant, rigid-body.
  std::string fit;                             // --fit as given, for the plant file's comments.
  IdentifyOptions options;                     // What is fitted and how; no progress callback.
  std::string out;                             // The plant file to write ("" without --out).
  std::string report_page;                     // The page to write ("" for none).
  bool json = false;                           // The report as one JSON object.
  bool force = false;                          // Write --out despite a model mismatch.
};

// Reads and checks every option, --out and the page as outputs too (check_output_file); throws
// UsageError naming the option.
IdentifyJob read_identify_job(const po::variables_map& vm);

}  // namespace quadtune
