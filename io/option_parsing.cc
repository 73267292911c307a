#include "io/option_parsing.h"

#include <algorithm>
#include <cctype>
#include <map>
#include <string_view>

#include <fmt/format.h>
#include <omp.h>

#include "io/option_errors.h"
#include "io/usage_error.h"

namespace quadtune {

namespace {

using option_detail::is_list;
using option_detail::join;
using option_detail::rethrow_as_usage;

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
