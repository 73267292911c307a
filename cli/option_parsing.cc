#include "cli/option_parsing.h"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <string_view>
#include <type_traits>
#include <utility>

#include <boost/lexical_cast.hpp>
#include <fmt/format.h>
#include <omp.h>

#include "cli/usage_error.h"
#include "core/file_checks.h"
#include "core/nearest_name.h"
#include "core/text_fields.h"

namespace quadtune {

bool parse_number(const std::string& text, double& value) {
  const char* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, value);
  return !text.empty() && ec == std::errc() && ptr == end && std::isfinite(value);
}

namespace {

std::string bare(std::string name) {
  name.erase(0, name.find_first_not_of('-'));
  return name;
}

std::string join(const std::vector<std::string>& items, const char* separator) {
  std::string out;
  for (const std::string& item : items) out += (out.empty() ? "" : separator) + item;
  return out;
}

std::string unknown_message(const std::string& what, const std::string& name,
                            const po::options_description& description) {
  const std::string nearest = nearest_option(name, description);
  return nearest.empty() ? fmt::format("{} {}: see --help for the options", what, quote(name))
                         : fmt::format("{} {} (did you mean '{}'?)", what, quote(name), nearest);
}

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

// A typed_value whose tokens are parsed and checked by `check` instead of lexical_cast, so the
// stored value is the plain T that vm[name].as<T>() returns.
template <typename T>
class CheckedValue : public po::typed_value<T>, public DescribedValue {
 public:
  CheckedValue(ValueCheck<T> check, std::string allowed)
      : po::typed_value<T>(nullptr), check_(std::move(check)), allowed_(std::move(allowed)) {}

  void xparse(boost::any& store, const std::vector<std::string>& tokens) const override {
    if (tokens.empty()) {  // A switch given alone: its implicit value.
      po::typed_value<T>::xparse(store, tokens);
      return;
    }
    if (!store.empty()) throw po::multiple_occurrences();
    const std::string token = join(tokens, " ");
    T value{};
    const std::string problem = tokens.size() == 1 ? check_(token, value) : allowed_;
    if (!problem.empty()) throw BadValue(token, problem);
    store = boost::any(value);
  }
  const std::string& allowed() const override { return allowed_; }

  // --help's "arg (=0.15)": Boost writes a double default with 17 digits (0.14999999999999999);
  // this shows its shortest text that reads back to the same double.
  std::string name() const override {
    std::string text = po::typed_value<T>::name();
    if constexpr (std::is_floating_point_v<T>) {
      boost::any value;
      if (this->apply_default(value)) {
        const T v = boost::any_cast<T>(value);
        const std::string boost_text = "(=" + boost::lexical_cast<std::string>(v) + ")";
        const auto at = text.rfind(boost_text);
        if (at != std::string::npos) text.replace(at, boost_text.size(), fmt::format("(={})", v));
      }
    }
    return text;
  }

 private:
  ValueCheck<T> check_;
  std::string allowed_;
};

// A repeatable text option: each occurrence appends.
class CheckedList : public po::typed_value<std::vector<std::string>>, public DescribedValue {
 public:
  CheckedList(ValueCheck<std::string> check, std::string allowed)
      : po::typed_value<std::vector<std::string>>(nullptr),
        check_(std::move(check)),
        allowed_(std::move(allowed)) {}

  void xparse(boost::any& store, const std::vector<std::string>& tokens) const override {
    if (store.empty()) store = boost::any(std::vector<std::string>());
    auto& items = boost::any_cast<std::vector<std::string>&>(store);
    for (const std::string& token : tokens) {
      std::string value;
      const std::string problem = check_(token, value);
      if (!problem.empty()) throw BadValue(token, problem);
      items.push_back(value);
    }
  }
  const std::string& allowed() const override { return allowed_; }

 private:
  ValueCheck<std::string> check_;
  std::string allowed_;
};

// The whole token as one number of type T (std::from_chars: no locale, no leading space, no
// trailing text); a leading '+' is allowed, as people write it.
template <typename T>
bool parse_whole_number(const std::string& token, T& value) {
  const char* first = token.data();
  const char* last = first + token.size();
  if (first != last && *first == '+' && last - first > 1 && first[1] != '-') ++first;
  if (first == last) return false;
  const auto [ptr, ec] = std::from_chars(first, last, value);
  return ec == std::errc() && ptr == last;
}

template <typename I>
po::typed_value<I>* integer_value(I lower, I upper) {
  const std::string allowed = upper == std::numeric_limits<I>::max()
                                  ? fmt::format("must be an integer >= {}", lower)
                                  : fmt::format("must be an integer in [{}, {}]", lower, upper);
  return new CheckedValue<I>(
      [=](const std::string& token, I& value) {
        return parse_whole_number(token, value) && value >= lower && value <= upper ? std::string()
                                                                                    : allowed;
      },
      allowed);
}

// The rules every text value keeps, so that it reads back from a config file as it was given.
std::string text_problem(const std::string& token) {
  for (const char c : token) {
    const auto u = static_cast<unsigned char>(c);
    if (u < 0x20 || u == 0x7f) return "must be text without control characters";
  }
  if (token.find(" #") != std::string::npos || token.find("\t#") != std::string::npos) {
    return "must not hold ' #', which a config file reads as the start of a comment";
  }
  return "";
}

// Rewrites Boost's messages into one line that names the option, the value and what is allowed.
[[noreturn]] void rethrow_as_usage(const po::error& e, const po::options_description& description) {
  if (const auto* unknown = dynamic_cast<const po::unknown_option*>(&e)) {
    const std::string given = unknown->get_option_name();
    std::string name = bare(given);
    name = name.substr(0, name.find('='));  // Boost keeps the value of --name=value.
    // "-kd" for "--kd": the word is right, the dashes are not.
    if (given.rfind("--", 0) != 0 && description.find_nothrow(name, false) != nullptr) {
      throw UsageError(
          fmt::format("unknown option '{}': long options take two dashes, as --{}", given, name));
    }
    throw UsageError(unknown_message("unknown option", name, description));
  }
  if (const auto* bad = dynamic_cast<const BadValue*>(&e)) {
    throw UsageError(fmt::format("option '{}' = {}: {}", bare(bad->get_option_name()),
                                 quote(bad->token()), bad->allowed()));
  }
  if (const auto* twice = dynamic_cast<const po::multiple_occurrences*>(&e)) {
    throw UsageError(fmt::format("option '{}' is given more than once: give it once",
                                 bare(twice->get_option_name())));
  }
  if (const auto* syntax = dynamic_cast<const po::invalid_command_line_syntax*>(&e)) {
    const std::string name = bare(syntax->get_option_name());
    if (syntax->kind() == po::invalid_syntax::missing_parameter) {
      const po::option_description* option = description.find_nothrow(name, false);
      const auto* described =
          option ? dynamic_cast<const DescribedValue*>(option->semantic().get()) : nullptr;
      throw UsageError(fmt::format("option '{}' needs a value{}", name,
                                   described ? ": it " + described->allowed() : ""));
    }
    if (syntax->kind() == po::invalid_syntax::extra_parameter) {
      throw UsageError(
          fmt::format("option '{}' takes no value: give it alone, as --{}", name, name));
    }
  }
  if (const auto* named = dynamic_cast<const po::error_with_option_name*>(&e)) {
    const std::string name = bare(named->get_option_name());
    if (!name.empty()) throw UsageError(fmt::format("option '{}': {}", name, one_line(e.what())));
  }
  throw UsageError(one_line(e.what()));
}

bool is_list(const po::option_description& option) {
  return dynamic_cast<const po::typed_value<std::vector<std::string>>*>(option.semantic().get()) !=
         nullptr;
}

// Positional arguments (Boost drops them silently) and options given twice.
void check_command_line(const po::parsed_options& parsed, const po::options_description& all) {
  std::map<std::string, std::vector<std::string>> seen;
  for (const po::option& o : parsed.options) {
    if (o.position_key >= 0 || o.string_key.empty()) {
      throw UsageError(fmt::format(
          "unexpected argument {}: every argument is an option, --name value or --name=value (a "
          "switch takes a value only as --name=value)",
          quote(join(o.original_tokens.empty() ? o.value : o.original_tokens, " "))));
    }
    const po::option_description* option = all.find_nothrow(o.string_key, false);
    // "--out --gains=x": the word after an option that needs a value is another option, not the
    // value (Boost takes it as one; `out=True` in Python gave a file of that name).
    if (option != nullptr && option->semantic()->min_tokens() > 0 &&
        o.original_tokens.size() == 2 && o.original_tokens[1].rfind("--", 0) == 0) {
      throw UsageError(fmt::format(
          "option '{}' needs a value: the word after it, {}, is an option (a value that starts "
          "with '--' is given as --{}=VALUE)",
          o.string_key, quote(o.original_tokens[1]), o.string_key));
    }
    if (option == nullptr || is_list(*option) || option->semantic()->max_tokens() == 0) continue;
    auto [it, first] = seen.emplace(o.string_key, o.value);
    if (!first) {
      throw UsageError(fmt::format("option '{}' is given twice ({}, then {}): give it once",
                                   o.string_key, quote(join(it->second, " ")),
                                   quote(join(o.value, " "))));
    }
  }
}

}  // namespace

bool Range::contains(double x) const {
  if (!std::isfinite(x)) return false;
  const bool above_lower = lower_open ? x > lower : x >= lower;
  const bool below_upper = upper_open ? x < upper : x <= upper;
  return above_lower && below_upper;
}

std::string Range::describe() const {
  const bool has_lower = std::isfinite(lower), has_upper = std::isfinite(upper);
  if (!has_lower && !has_upper) return "a finite number";
  if (!has_upper) return fmt::format("a finite number {} {}", lower_open ? ">" : ">=", lower);
  if (!has_lower) return fmt::format("a finite number {} {}", upper_open ? "<" : "<=", upper);
  return fmt::format("a number in {}{}, {}{}", lower_open ? "(" : "[", lower, upper,
                     upper_open ? ")" : "]");
}

po::typed_value<double>* number(Range range) {
  const std::string allowed = "must be " + range.describe();
  return new CheckedValue<double>(
      [=](const std::string& token, double& value) {
        return parse_whole_number(token, value) && range.contains(value) ? std::string() : allowed;
      },
      allowed);
}

po::typed_value<int>* integer(int lower, int upper) { return integer_value(lower, upper); }
po::typed_value<long>* integer(long lower, long upper) { return integer_value(lower, upper); }

po::typed_value<bool>* switch_value(bool default_value) {
  auto* value = optional_switch();
  value->default_value(default_value);
  return value;
}

po::typed_value<bool>* optional_switch() {
  const std::string allowed = "must be true or false (or yes/no, on/off, 1/0)";
  auto* value = new CheckedValue<bool>(
      [=](const std::string& token, bool& v) {
        std::string word = token;
        std::transform(word.begin(), word.end(), word.begin(),
                       [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
        if (word == "true" || word == "yes" || word == "on" || word == "1") {
          v = true;
        } else if (word == "false" || word == "no" || word == "off" || word == "0") {
          v = false;
        } else {
          return allowed;
        }
        return std::string();
      },
      allowed);
  value->implicit_value(true);
  return value;
}

namespace {

// The rule of text() and text_list(): text_problem's, then `check`'s.
ValueCheck<std::string> text_rule(ValueCheck<std::string> check) {
  return [check](const std::string& token, std::string& value) {
    value = token;
    std::string problem = text_problem(token);
    if (problem.empty() && check) problem = check(token, value);
    return problem;
  };
}

}  // namespace

po::typed_value<std::string>* text(ValueCheck<std::string> check) {
  return new CheckedValue<std::string>(text_rule(std::move(check)), "must be text");
}

po::typed_value<std::string>* one_of(const std::vector<std::string>& words) {
  std::string list;
  for (std::size_t i = 0; i < words.size(); ++i) {
    list += fmt::format("{}'{}'", i == 0 ? "" : i + 1 == words.size() ? " or " : ", ", words[i]);
  }
  const std::string allowed = "must be " + list;
  return new CheckedValue<std::string>(
      [=](const std::string& token, std::string& value) {
        value = token;
        return std::find(words.begin(), words.end(), token) != words.end() ? std::string()
                                                                           : allowed;
      },
      allowed);
}

po::typed_value<std::string>* unsigned_text() {
  const std::string allowed = "must be an unsigned integer below 2^64";
  return new CheckedValue<std::string>(
      [=](const std::string& token, std::string& value) {
        std::uint64_t parsed = 0;
        value = token;
        const char* end = token.data() + token.size();
        const auto [ptr, ec] = std::from_chars(token.data(), end, parsed);
        return !token.empty() && ec == std::errc() && ptr == end ? std::string() : allowed;
      },
      allowed);
}

po::typed_value<std::vector<std::string>>* text_list(ValueCheck<std::string> check) {
  return new CheckedList(text_rule(std::move(check)), "must be text");
}

std::string nearest_option(const std::string& name, const po::options_description& description) {
  std::vector<std::string> names;
  for (const auto& option : description.options()) names.push_back(option->long_name());
  return nearest_name(name, names);
}

std::string format_config(const po::variables_map& vm, const po::options_description& description,
                          const std::vector<std::string>& skip) {
  std::string out;
  for (const auto& option : description.options()) {
    const std::string& name = option->long_name();
    if (vm.count(name) == 0 || std::find(skip.begin(), skip.end(), name) != skip.end()) continue;
    const boost::any& value = vm[name].value();
    if (const auto* d = boost::any_cast<double>(&value)) {
      out += fmt::format("{} = {}\n", name, *d);
    } else if (const auto* i = boost::any_cast<int>(&value)) {
      out += fmt::format("{} = {}\n", name, *i);
    } else if (const auto* l = boost::any_cast<long>(&value)) {
      out += fmt::format("{} = {}\n", name, *l);
    } else if (const auto* b = boost::any_cast<bool>(&value)) {
      out += fmt::format("{} = {}\n", name, *b ? "true" : "false");
    } else if (const auto* t = boost::any_cast<std::string>(&value)) {
      out += fmt::format("{} = {}\n", name, trim(*t));
    } else if (const auto* list = boost::any_cast<std::vector<std::string>>(&value)) {
      for (const std::string& item : *list) out += fmt::format("{} = {}\n", name, trim(item));
    }
  }
  return out;
}

std::uint64_t parse_unsigned(const std::string& text, const std::string& option) {
  std::uint64_t value = 0;
  const char* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, value);
  if (text.empty() || ec != std::errc() || ptr != end) {
    throw UsageError(fmt::format("option '{}' = {}: must be an unsigned integer below 2^64", option,
                                 quote(text)));
  }
  return value;
}

void parse_config_text(const std::string& text, const std::string& where,
                       const po::options_description& description, po::variables_map& vm,
                       const po::options_description* command_line_only,
                       ConfigKeyPlaces* earlier_files) {
  po::parsed_options parsed(&description);
  std::map<std::string, int> first_line;  // Of each single-valued key.
  ConfigKeyPlaces places;                 // Of every key, for the files read after this one.
  std::size_t start = 0;
  // A UTF-8 byte order mark, as some editors write, is not part of the first key.
  if (text.rfind("\xEF\xBB\xBF", 0) == 0) start = 3;
  for (int number = 1; start <= text.size(); ++number) {
    std::size_t end = text.find('\n', start);
    if (end == std::string::npos) end = text.size();
    std::string line = text.substr(start, end - start);
    start = end + 1;
    const std::string at = fmt::format("{} line {}", where, number);
    if (!line.empty() && line.back() == '\r') line.pop_back();  // CRLF line ends.
    for (std::size_t i = 0; i < line.size(); ++i) {
      const auto c = static_cast<unsigned char>(line[i]);
      if ((c < 0x20 && c != '\t') || c == 0x7f) {
        throw UsageError(fmt::format(
            "{}: holds the control byte 0x{:02x} at column {}: a config file is text, one 'key = "
            "value' per line",
            at, c, i + 1));
      }
    }
    line = trim(line);
    if (line.empty() || line[0] == '#') continue;
    // A comment may also end a line, after a blank.
    for (std::size_t i = 1; i < line.size(); ++i) {
      if (line[i] == '#' && (line[i - 1] == ' ' || line[i - 1] == '\t')) {
        line = trim(line.substr(0, i));
        break;
      }
    }
    if (line[0] == '[') {
      throw UsageError(fmt::format(
          "{}: {} is a section header; a config file has no sections, only 'key = value' lines", at,
          quote(line)));
    }
    const std::size_t eq = line.find('=');
    if (eq == std::string::npos) {
      throw UsageError(fmt::format("{}: {} is not a 'key = value' line", at, quote(line)));
    }
    const std::string key = trim(line.substr(0, eq));
    const std::string value = trim(line.substr(eq + 1));
    if (key.empty()) {
      throw UsageError(fmt::format("{}: {} has no key before '='", at, quote(line)));
    }
    const po::option_description* option = description.find_nothrow(key, false);
    if (option == nullptr) {
      if (command_line_only && command_line_only->find_nothrow(key, false)) {
        throw UsageError(
            fmt::format("{}: key {} is a command-line option, not a config key: give it as --{}",
                        at, quote(key), key));
      }
      if (key.rfind("--", 0) == 0 && description.find_nothrow(bare(key), false)) {
        throw UsageError(fmt::format("{}: key {}: write the key without '--', as '{} = {}'", at,
                                     quote(key), bare(key), value));
      }
      // A command's config file has its keys in --help; a gains or plant file's are listed here.
      if (command_line_only == nullptr && nearest_option(key, description).empty()) {
        std::vector<std::string> keys;
        for (const auto& known : description.options()) keys.push_back(known->long_name());
        throw UsageError(fmt::format("{}: unknown key {}; the keys it may hold: {}", at, quote(key),
                                     join(keys, ", ")));
      }
      throw UsageError(unknown_message(at + ": unknown key", key, description));
    }
    // Values from two files would not combine: the first file's would win unseen.
    if (earlier_files != nullptr) {
      if (const auto earlier = earlier_files->find(key); earlier != earlier_files->end()) {
        throw UsageError(fmt::format(
            "{}: key '{}' is set again (first in {}): set each key in one config file only, or "
            "on the command line, which wins over the files",
            at, key, earlier->second));
      }
      places.emplace(key, at);
    }
    if (!is_list(*option)) {
      const auto [it, first] = first_line.emplace(key, number);
      if (!first) {
        throw UsageError(
            fmt::format("{}: key '{}' is given again (first on line {}): give each "
                        "key once",
                        at, key, it->second));
      }
    }
    // Checked here, with its line, even if the command line overrides it.
    try {
      boost::any scratch;
      option->semantic()->parse(scratch, {value}, false);
    } catch (const BadValue& e) {
      throw UsageError(fmt::format("{}: key '{}' = {}: {}", at, key, quote(value), e.allowed()));
    } catch (const po::error& e) {
      throw UsageError(
          fmt::format("{}: key '{}' = {}: {}", at, key, quote(value), one_line(e.what())));
    }
    po::option parsed_option(key, {value});
    parsed_option.original_tokens = {key, value};
    parsed.options.push_back(std::move(parsed_option));
  }
  try {
    po::store(parsed, vm);
  } catch (const po::error& e) {
    try {
      rethrow_as_usage(e, description);
    } catch (const UsageError& u) {
      throw UsageError(fmt::format("{}: {}", where, u.what()));
    }
  }
  if (earlier_files != nullptr) earlier_files->insert(places.begin(), places.end());
}

void parse_config_file(const std::string& path, const po::options_description& description,
                       po::variables_map& vm, const std::string& kind,
                       const po::options_description* command_line_only,
                       ConfigKeyPlaces* earlier_files) {
  const std::string where = fmt::format("{} {}", kind, quote(path));
  if (path.empty()) throw UsageError(fmt::format("{}: no file name given", where));
  if (const std::string reason = unreadable_file_reason(path); !reason.empty()) {
    throw UsageError(
        fmt::format("{} {}{}", where, reason,
                    reason == "does not exist" ? " (a readable text file is needed)" : ""));
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    throw UsageError(fmt::format("{} cannot be read: {}", where, std::strerror(errno)));
  }
  std::string contents(kMaxConfigFileBytes + 1, '\0');
  in.read(contents.data(), static_cast<std::streamsize>(contents.size()));
  if (in.bad()) {
    throw UsageError(fmt::format("{} cannot be read: {}", where, std::strerror(errno)));
  }
  contents.resize(static_cast<std::size_t>(in.gcount()));
  if (contents.size() > kMaxConfigFileBytes) {
    throw UsageError(
        fmt::format("{} is larger than {} bytes: not a config file", where, kMaxConfigFileBytes));
  }
  parse_config_text(contents, where, description, vm, command_line_only, earlier_files);
}

po::variables_map parse_arguments(const std::vector<std::string>& args,
                                  const po::options_description& cli_only,
                                  const po::options_description& configurable) {
  po::options_description all;
  all.add(cli_only).add(configurable);
  po::variables_map vm;
  try {
    // No abbreviations: every option is spelled out, so a typo is an error, not a guess.
    const int style =
        po::command_line_style::default_style & ~po::command_line_style::allow_guessing;
    const po::parsed_options parsed = po::command_line_parser(args).options(all).style(style).run();
    check_command_line(parsed, all);
    po::store(parsed, vm);
  } catch (const po::error& e) {
    rethrow_as_usage(e, all);
  }
  if (vm.count("config") != 0) {
    ConfigKeyPlaces places;
    for (const std::string& path : vm["config"].as<std::vector<std::string>>()) {
      parse_config_file(path, configurable, vm, "config file", &cli_only, &places);
    }
  }
  try {
    po::notify(vm);
  } catch (const po::error& e) {
    rethrow_as_usage(e, all);
  }
  return vm;
}

void reject_given_options(const po::variables_map& vm, const std::vector<std::string>& allowed,
                          const std::string& why) {
  for (const auto& [name, value] : vm) {
    if (value.defaulted() || std::find(allowed.begin(), allowed.end(), name) != allowed.end()) {
      continue;
    }
    throw UsageError(fmt::format("option '{}' {}", name, why));
  }
}

std::string recorded_command(const std::string& command, const std::vector<std::string>& args,
                             const std::vector<std::string>& dropped) {
  std::string text = "quadtune " + command;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& word = args[i];
    bool drop = word == "--overwrite" || word.rfind("--overwrite=", 0) == 0;
    for (const std::string& option : dropped) {
      if (word == option) {
        ++i;  // Its value is the next word.
        drop = true;
      } else if (word.rfind(option + "=", 0) == 0) {
        drop = true;
      }
    }
    if (drop) continue;
    std::string shown = word;
    for (char& c : shown) {
      if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) c = '?';
    }
    // Plain only when no character means anything to the shell.
    const bool plain = !shown.empty() && std::all_of(shown.begin(), shown.end(), [](char c) {
      return std::isalnum(static_cast<unsigned char>(c)) ||
             std::string_view("_@%+=:,./-").find(c) != std::string_view::npos;
    });
    if (plain) {
      text += " " + shown;
      continue;
    }
    text += " '";
    for (char c : shown) text += c == '\'' ? std::string("'\\''") : std::string(1, c);
    text += "'";
  }
  return text;
}

int default_thread_count() { return std::clamp(omp_get_num_procs(), 1, kMaxThreads); }

}  // namespace quadtune
