// Tune presets: named sets of option values (presets/*.ini, compiled in) that stand between the
// built-in defaults and what a user gives. `--preset NAME` picks one (the default: the first,
// robust); the command line and --config files win over it, and config.ini records every value
// it set, so that --resume needs no preset of its own.
#pragma once

#include <string>
#include <vector>

#include "io/option_parsing.h"

namespace quadtune {

// The presets' names, the default first.
std::vector<std::string> tune_preset_names();

// --preset.
po::options_description tune_preset_options();

// Sets, in `vm`, the values of --preset's preset for every key the command line and the config
// files left at its built-in default; `configurable` are the command's config keys (a preset
// key outside them is an error naming the preset).
void apply_tune_preset(po::variables_map& vm, const po::options_description& configurable);

}  // namespace quadtune
