// The front end's option parsing, shared by every subcommand (Boost.Program_options): the command
// line and the --config files it names. Includes io/option_values.h for the value semantics
// (number(), text(), ...) and io/config_files.h for config files (parse_config_file,
// format_config, ...), which the commands that include this header use through it.
//
// The command line wins over the config files. Every error is a UsageError whose one-line message
// names the option or key (and the file and line), the value and what is allowed:
//   option 'hold' = '-1': must be a number in [0, 3600]
//   unknown option 'kdd' (did you mean 'kd'?)
//   option 'kd' is given twice ('1', then '2'): give it once
#pragma once

#include <string>
#include <vector>

#include <boost/program_options.hpp>

#include "io/config_files.h"
#include "io/option_values.h"

namespace quadtune {

namespace po = boost::program_options;

// Parses `args` (without the program and subcommand names) against `cli_only` + `configurable`,
// then every --config file against `configurable`, in order. Throws UsageError for an unknown
// option, a bad value, an option given twice, a positional argument, a bad config file or a key
// set in two config files (the message names both files and lines).
po::variables_map parse_arguments(const std::vector<std::string>& args,
                                  const po::options_description& cli_only,
                                  const po::options_description& configurable);

// "quadtune COMMAND ARGS..." for a file header, with the options in `dropped` and their values
// left out (a file must not depend on its own name or on the thread count), and --overwrite (a
// switch: whether the file may replace another, not what it holds), each word quoted for the
// shell where it needs it and control bytes shown as '?', so the result is one line.
std::string recorded_command(const std::string& command, const std::vector<std::string>& args,
                             const std::vector<std::string>& dropped);

// The most threads any command accepts, and the default: every core, within that limit.
inline constexpr int kMaxThreads = 1024;
int default_thread_count();

// Throws UsageError naming the first option given in `vm` (not defaulted) that is not in
// `allowed`, e.g. an option beside --resume; `why` ends the message.
void reject_given_options(const po::variables_map& vm, const std::vector<std::string>& allowed,
                          const std::string& why);

}  // namespace quadtune
