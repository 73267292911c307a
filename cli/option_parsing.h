// Command line and config file parsing shared by every subcommand (Boost.Program_options).
//
// A config file ("key = value" lines, '#' comments) takes exactly the keys of the command line's
// configurable options; the command line wins over the file. Every error is a UsageError whose
// one-line message names the option or key (and the file and line), the value and what is
// allowed:
//   option 'hold' = '-1': must be a number in [0, 3600]
//   config file 'f.ini' line 3: unknown key 'kdd' (did you mean 'kd'?)
//   config file 'f.ini' line 7: key 'kd' is given again (first on line 2): give each key once
//
// The value semantics below check each value as it is parsed, so that a bad value is reported
// with its key and place before any work starts: numbers must be finite and in range (Boost
// alone accepts "nan" and "inf" for a double), integers must fit, text must be one of the
// allowed words.
#pragma once

#include <cstdint>
#include <functional>
#include <limits>
#include <map>
#include <string>
#include <vector>

#include <boost/program_options.hpp>

namespace quadtune {

namespace po = boost::program_options;

// An interval of the real line, for the message and the check.
struct Range {
  double lower = -std::numeric_limits<double>::infinity();
  double upper = std::numeric_limits<double>::infinity();
  bool lower_open = false;
  bool upper_open = false;

  bool contains(double x) const;
  // "a finite number", "a number >= 0", "a number > 0", "a number in (0, 1]", ...
  std::string describe() const;

  static Range any() { return {}; }
  static Range at_least(double lo) { return {lo, std::numeric_limits<double>::infinity()}; }
  static Range above(double lo) {
    return {lo, std::numeric_limits<double>::infinity(), true, false};
  }
  static Range closed(double lo, double hi) { return {lo, hi}; }                    // [lo, hi]
  static Range open_closed(double lo, double hi) { return {lo, hi, true, false}; }  // (lo, hi]
  static Range closed_open(double lo, double hi) { return {lo, hi, false, true}; }  // [lo, hi)
  static Range open(double lo, double hi) { return {lo, hi, true, true}; }          // (lo, hi)
};

// Checks `token` and sets `value`; returns "" when it is allowed, else what is allowed
// ("must be ..."), which the message quotes after the key and the value.
template <typename T>
using ValueCheck = std::function<std::string(const std::string& token, T& value)>;

// Whether the whole of `text` is a finite number (std::from_chars), then in `value`.
bool parse_number(const std::string& text, double& value);

// A double that must be finite and in `range`.
po::typed_value<double>* number(Range range = Range::any());
// An integer in [lower, upper] (decimal, no exponent).
po::typed_value<int>* integer(int lower, int upper);
po::typed_value<long>* integer(long lower, long upper);
// A switch: --name alone means true; a value must be true/false (or yes/no, on/off, 1/0).
po::typed_value<bool>* switch_value(bool default_value = false);
// The same without a default: absent unless given, so that a config file records it only then.
po::typed_value<bool>* optional_switch();
// Text: no control bytes and no " #" (which a config file would read as a comment); `check`,
// when given, adds its own rule.
po::typed_value<std::string>* text(ValueCheck<std::string> check = nullptr);
// Text, one of `words`.
po::typed_value<std::string>* one_of(const std::vector<std::string>& words);
// An unsigned 64-bit integer kept as its text (seeds).
po::typed_value<std::string>* unsigned_text();
// A repeatable text option: every occurrence is checked and kept, in order.
po::typed_value<std::vector<std::string>>* text_list(ValueCheck<std::string> check = nullptr);

// Parses `args` (without the program and subcommand names) against `cli_only` + `configurable`,
// then every --config file against `configurable`, in order. Throws UsageError for an unknown
// option, a bad value, an option given twice, a positional argument, a bad config file or a key
// set in two config files (the message names both files and lines).
po::variables_map parse_arguments(const std::vector<std::string>& args,
                                  const po::options_description& cli_only,
                                  const po::options_description& configurable);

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

// "quadtune COMMAND ARGS..." for a file header, with the options in `dropped` and their values
// left out (a file must not depend on its own name or on the thread count), and --overwrite (a
// switch: whether the file may replace another, not what it holds), each word quoted for the
// shell where it needs it and control bytes shown as '?', so the result is one line.
std::string recorded_command(const std::string& command, const std::vector<std::string>& args,
                             const std::vector<std::string>& dropped);

// The most threads any command accepts, and the default: every core, within that limit.
inline constexpr int kMaxThreads = 1024;
int default_thread_count();

// The largest config or gains file read (bytes): anything larger is not a config file.
inline constexpr std::size_t kMaxConfigFileBytes = 1 << 20;

// The option in `description` nearest to `name` by edit distance, or "" if none is close.
std::string nearest_option(const std::string& name, const po::options_description& description);

// "key = value" lines for every option of `description` that has a value in `vm`, in the
// description's order, readable back by parse_config_file to the same values (numbers in their
// shortest round-trip form, text trimmed). Options named in `skip` are left out.
std::string format_config(const po::variables_map& vm, const po::options_description& description,
                          const std::vector<std::string>& skip = {});

// An unsigned 64-bit integer in decimal; throws UsageError naming `option` otherwise.
std::uint64_t parse_unsigned(const std::string& text, const std::string& option);

// Throws UsageError naming the first option given in `vm` (not defaulted) that is not in
// `allowed`, e.g. an option beside --resume; `why` ends the message.
void reject_given_options(const po::variables_map& vm, const std::vector<std::string>& allowed,
                          const std::string& why);

}  // namespace quadtune
