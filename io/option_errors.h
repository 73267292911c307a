// The errors of option parsing, internal to the three files that parse (io/option_values.cc,
// io/config_files.cc, io/option_parsing.cc); commands include io/option_parsing.h instead.
//
// A checked value (io/option_values.h) throws BadValue for a token its check refuses and is a
// DescribedValue, so that a missing value's message says what it accepts. rethrow_as_usage turns
// these and Boost's own errors into the one-line UsageError of io/usage_error.h, naming the
// option, the value and what is allowed.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include <boost/program_options.hpp>

namespace quadtune::option_detail {

namespace po = boost::program_options;

// What a checked value accepts, for the message about a missing value.
class DescribedValue {
 public:
  virtual ~DescribedValue() = default;
  virtual const std::string& allowed() const = 0;
};

// A value that its check refused; Boost adds the option's name on the way out of store().
class BadValue : public po::error_with_option_name {
 public:
  BadValue(std::string token, std::string allowed)
      : po::error_with_option_name("option '%canonical_option%' has a bad value"),
        token_(std::move(token)),
        allowed_(std::move(allowed)) {}
  ~BadValue() noexcept override = default;
  const std::string& token() const { return token_; }
  const std::string& allowed() const { return allowed_; }

 private:
  std::string token_;
  std::string allowed_;
};

// `name` without its leading dashes.
std::string bare(std::string name);

// `items` with `separator` between them.
std::string join(const std::vector<std::string>& items, const char* separator);

// "WHAT 'name' (did you mean 'nearest'?)", or "...: see --help for the options" when no option of
// `description` is near.
std::string unknown_message(const std::string& what, const std::string& name,
                            const po::options_description& description);

// Whether `option` is repeatable (a text_list), so that giving it again is no error.
bool is_list(const po::option_description& option);

// Rewrites Boost's messages into one line that names the option, the value and what is allowed;
// always throws UsageError.
[[noreturn]] void rethrow_as_usage(const po::error& e, const po::options_description& description);

}  // namespace quadtune::option_detail
