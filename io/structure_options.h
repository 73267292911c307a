// The controller's structure (core/controller_structure.h) on the command line and in gains
// files: `--structure seed|flight-stack` and the fields one by one (`--tilt-limit`,
// `--thrust-priority`, `--thrust-budget`, `--allocation`), which override it. A gains file
// carries the structure its gains were tuned with, as the keys of the fields that differ from
// the seed's; a file without them is the seed's structure (as every file written before there
// were structures).
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "io/option_parsing.h"
#include "core/controller_structure.h"
#include "core/vehicle.h"

namespace quadtune {

po::options_description structure_options();

// `structure` (a gains file's, or the seed's) with --structure and the field options of `vm`
// applied; whether any was given. --structure flight-stack limits the tilt to
// sustainable_tilt_rad(model) (core/vehicle.h) unless --tilt-limit says otherwise. Throws
// UsageError naming the option.
bool apply_structure_options(const po::variables_map& vm, const VehicleParams& model,
                             ControllerStructure& structure);

// The structure a gains file's keys give (`vm` holds the file's keys); throws UsageError naming
// the file.
ControllerStructure read_structure_from_file(const po::variables_map& vm, const std::string& path);

// Every field's key and value, as a gains file writes them, in the order the file does.
std::vector<std::pair<std::string, std::string>> structure_field_values(
    const ControllerStructure& s);

// The keys and values (as a gains file writes them) of the fields that differ from the seed's.
std::vector<std::pair<std::string, std::string>> structure_keys(const ControllerStructure& s);

// The options that fly the seed's structure on top of `vm`'s: "--structure seed", and for each
// field key `vm` gives (a --config file's among them, which a name does not undo) that key at the
// seed's value, e.g. " --drag-feedforward 0".
std::string seed_structure_arguments(const po::variables_map& vm);

// "key = value" lines of structure_keys ("" for the seed's), for a gains file.
std::string format_structure_ini(const ControllerStructure& structure);

// Whether `key` names a field of the structure (a gains file's key: not the shorthand).
bool is_structure_key(const std::string& key);

// The structure `keys` give (each a field's key and its value as text), checked as a gains
// file's are; throws UsageError naming `where`.
ControllerStructure structure_from_keys(
    const std::vector<std::pair<std::string, std::string>>& keys, const std::string& where);

}  // namespace quadtune
