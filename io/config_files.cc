#include "io/config_files.h"

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <utility>

#include <fmt/format.h>

#include "io/option_errors.h"
#include "io/usage_error.h"
#include "core/file_checks.h"
#include "core/nearest_name.h"
#include "core/text_fields.h"

namespace quadtune {

using option_detail::BadValue;
using option_detail::bare;
using option_detail::is_list;
using option_detail::join;
using option_detail::rethrow_as_usage;
using option_detail::unknown_message;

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

namespace {

// The text of a config file's line `line` (at `at`): without its CRLF end, the blanks around it
// and a comment; "" for a blank or comment line. Throws UsageError for a control byte.
std::string config_line_text(std::string line, const std::string& at) {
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
  if (line.empty() || line[0] == '#') return "";
  // A comment may also end a line, after a blank.
  for (std::size_t i = 1; i < line.size(); ++i) {
    if (line[i] == '#' && (line[i - 1] == ' ' || line[i - 1] == '\t')) {
      line = trim(line.substr(0, i));
      break;
    }
  }
  return line;
}

// Throws UsageError for `key` (at `at`, set to `value`), which names no option of `description`:
// a command-line option, a key written with '--', or the nearest key (with none near, the keys of
// a file without `command_line_only` are listed).
[[noreturn]] void throw_unknown_key(const std::string& at, const std::string& key,
                                    const std::string& value,
                                    const po::options_description& description,
                                    const po::options_description* command_line_only) {
  if (command_line_only && command_line_only->find_nothrow(key, false)) {
    throw UsageError(
        fmt::format("{}: key {} is a command-line option, not a config key: give it as --{}", at,
                    quote(key), key));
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

// Throws UsageError (at `at`) when `value` is not one that `option`, the option of `key`, takes.
void check_config_value(const po::option_description& option, const std::string& at,
                        const std::string& key, const std::string& value) {
  try {
    boost::any scratch;
    option.semantic()->parse(scratch, {value}, false);
  } catch (const BadValue& e) {
    throw UsageError(fmt::format("{}: key '{}' = {}: {}", at, key, quote(value), e.allowed()));
  } catch (const po::error& e) {
    throw UsageError(
        fmt::format("{}: key '{}' = {}: {}", at, key, quote(value), one_line(e.what())));
  }
}

}  // namespace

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
    line = config_line_text(line, at);
    if (line.empty()) continue;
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
    if (option == nullptr) throw_unknown_key(at, key, value, description, command_line_only);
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
    check_config_value(*option, at, key, value);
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

}  // namespace quadtune
