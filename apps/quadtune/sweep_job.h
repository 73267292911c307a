// The options of `quadtune sweep` and the job they describe, checked before any point is flown.
#pragma once

#include <string>
#include <vector>

#include "io/flight_options.h"
#include "io/option_parsing.h"
#include "sweep/sweep_table.h"

namespace quadtune {

// --help, --config, --out, --overwrite, --comment, --threads: options that never change a row
// and so stay out of the table's config lines.
po::options_description sweep_cli_options();
// Everything the table's config lines hold: the grid (--vary, --log, --per-scenario,
// --scenario-stream), then the scenario-set, cost and flight options.
po::options_description sweep_configurable_options();

struct SweepJob {
  std::string out;  // The CSV file to write.
  int threads = 1;
  // Lines for the header from the caller, e.g. the script that regenerates the file.
  std::vector<std::string> extra_comments;
  FlightSetup flight;      // The base flight the options describe.
  SweepSettings settings;  // The grid over it, checked by validate_sweep.
};

// Reads and checks every option; throws UsageError naming the option.
SweepJob read_sweep_job(const po::variables_map& vm);

}  // namespace quadtune
