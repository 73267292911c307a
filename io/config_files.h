// Config files (INI): reading them against an options_description, and writing them back.
//
// A config file ("key = value" lines, '#' comments, no sections) takes exactly the keys of the
// command line's configurable options; the command line wins over the file. Every error is a
// UsageError whose one-line message names the file (as its kind: config, gains or plant file) and
// line, the key, the value and what is allowed:
//   config file 'f.ini' line 3: unknown key 'kdd' (did you mean 'kd'?)
//   config file 'f.ini' line 7: key 'kd' is given again (first on line 2): give each key once
// Each value is checked by its option's value semantics (io/option_values.h) on its line, even
// when the command line overrides it.
#pragma once

#include <cstddef>
#include <map>
#include <string>
#include <vector>

#include <boost/program_options.hpp>

namespace quadtune {

namespace po = boost::program_options;

// Where each key of the config files read so far was set, as "config file 'a.ini' line 2".
using ConfigKeyPlaces = std::map<std::string, std::string>;

// Parses an INI file against `description` into `vm` (keys already in `vm` win; their values in
// the file are still checked). Throws UsageError naming the file (as `kind`, e.g. "gains file")
// and the line: a missing, unreadable or oversized file, a folder, binary bytes, a line that is
// not "key = value", a section header, an unknown or repeated key (named with the nearest key; with
// none near, the keys of a file without `command_line_only`, a gains or plant file, are listed,
// since --help lists only a command's), a bad value. Keys of `command_line_only`, when given, are
// named as such. With `earlier_files`, a key that an earlier
// file set is an error naming both places, and the file's own keys are added to it.
void parse_config_file(const std::string& path, const po::options_description& description,
                       po::variables_map& vm, const std::string& kind = "config file",
                       const po::options_description* command_line_only = nullptr,
                       ConfigKeyPlaces* earlier_files = nullptr);
// The same on text already in memory; `where` names it in messages ("config file 'x.ini'").
void parse_config_text(const std::string& text, const std::string& where,
                       const po::options_description& description, po::variables_map& vm,
                       const po::options_description* command_line_only = nullptr,
                       ConfigKeyPlaces* earlier_files = nullptr);

// The largest config or gains file read (bytes): anything larger is not a config file.
inline constexpr std::size_t kMaxConfigFileBytes = 1 << 20;

// The option in `description` nearest to `name` by edit distance, or "" if none is close.
std::string nearest_option(const std::string& name, const po::options_description& description);

// "key = value" lines for every option of `description` that has a value in `vm`, in the
// description's order, readable back by parse_config_file to the same values (numbers in their
// shortest round-trip form, text trimmed). Options named in `skip` are left out.
std::string format_config(const po::variables_map& vm, const po::options_description& description,
                          const std::vector<std::string>& skip = {});

}  // namespace quadtune
