// The value semantics of every option and config key (Boost.Program_options): each value is
// checked as it is parsed, so that a bad value is reported with its key and place before any work
// starts: numbers must be finite and in range (Boost alone accepts "nan" and "inf" for a double),
// integers must fit, text must be one of the allowed words.
//
// A value that its check refuses throws BadValue (io/option_errors.h), which parse_arguments
// (io/option_parsing.h) and parse_config_text (io/config_files.h) report as a UsageError that
// names the option or key, the value and what is allowed:
//   option 'hold' = '-1': must be a number in [0, 3600]
// The factories return a new value for options_description::add_options, which owns it.
#pragma once

#include <cstdint>
#include <functional>
#include <limits>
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

// An unsigned 64-bit integer in decimal; throws UsageError naming `option` otherwise.
std::uint64_t parse_unsigned(const std::string& text, const std::string& option);

}  // namespace quadtune
