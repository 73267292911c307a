#include "io/option_errors.h"

#include <fmt/format.h>

#include "io/config_files.h"
#include "io/usage_error.h"

namespace quadtune::option_detail {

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

}  // namespace quadtune::option_detail
