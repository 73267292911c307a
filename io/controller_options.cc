#include "io/controller_options.h"

#include <fmt/format.h>

#include "io/usage_error.h"

namespace quadtune {

std::string own_gains_sentence(ControllerKind controller) {
  const auto specs = extra_gain_specs(controller);
  if (specs.empty()) {
    return fmt::format("the {} controller has no gains beyond the 14", to_string(controller));
  }
  std::string names;
  for (const ExtraGainSpec& spec : specs)
    names += fmt::format("{}{}", names.empty() ? "" : ", ", spec.name);
  return fmt::format("the {} controller's own gains are {}", to_string(controller), names);
}

void check_gain_belongs(const std::string& name, ControllerKind controller,
                        const std::string& where) {
  ControllerKind owner;
  if (find_extra_gain(name, &owner) != nullptr && owner != controller) {
    throw UsageError(
        fmt::format("{}: {} is a gain of the {} controller, not of the {} controller; {}", where,
                    name, to_string(owner), to_string(controller), own_gains_sentence(controller)));
  }
}

po::options_description extra_gain_options() {
  po::options_description d("Extra gains of the controllers (each overrides --gains)");
  for (const ControllerKind kind : all_controller_kinds()) {
    for (const ExtraGainSpec& spec : extra_gain_specs(kind)) {
      d.add_options()(std::string(spec.name).c_str(),
                      number(spec.log_scaled ? Range::at_least(0.0) : Range::any()),
                      fmt::format("{} controller: {} (default {})", to_string(kind), spec.name,
                                  spec.default_value)
                          .c_str());
    }
  }
  return d;
}

ControllerKind read_controller_option(const po::variables_map& vm) {
  const std::string name = vm["controller"].as<std::string>();
  try {
    return parse_controller_kind(name);
  } catch (const std::invalid_argument& e) {
    throw UsageError(fmt::format("option 'controller' = {}: {}", quote(name), e.what()));
  }
}

void read_extra_gains_from_file(const po::variables_map& vm, const std::string& path,
                                Gains& gains) {
  const std::string where = fmt::format("gains file {}", quote(path));
  gains.controller = ControllerKind::kSeed;
  if (vm.count("controller")) {
    const std::string name = vm["controller"].as<std::string>();
    try {
      gains.controller = parse_controller_kind(name);
    } catch (const std::invalid_argument& e) {
      throw UsageError(fmt::format("{}: {}", where, e.what()));
    }
  }
  for (const auto& [name, value] : vm) check_gain_belongs(name, gains.controller, where);
  const auto specs = extra_gain_specs(gains.controller);
  std::string missing;
  gains.extra = {};
  for (std::size_t i = 0; i < specs.size(); ++i) {
    const std::string name(specs[i].name);
    if (vm.count(name) == 0) {
      missing += (missing.empty() ? "" : ", ") + name;
    } else {
      gains.extra[i] = vm[name].as<double>();
    }
  }
  if (!missing.empty()) {
    throw UsageError(
        fmt::format("{} lacks {}: a gains file of the {} controller gives all its {} "
                    "gains",
                    where, missing, to_string(gains.controller), kGainCount + specs.size()));
  }
}

bool apply_extra_gain_options(const po::variables_map& vm, Gains& gains) {
  const auto specs = extra_gain_specs(gains.controller);
  bool given = false;
  for (const auto& [name, value] : vm) {
    if (value.defaulted()) continue;
    check_gain_belongs(name, gains.controller, fmt::format("option '{}'", name));
  }
  for (std::size_t i = 0; i < specs.size(); ++i) {
    const std::string name(specs[i].name);
    if (vm.count(name)) {
      gains.extra[i] = vm[name].as<double>();
      given = true;
    }
  }
  return given;
}

std::string format_extra_gains_ini(const Gains& gains) {
  if (gains.controller == ControllerKind::kSeed) return "";
  std::string out = fmt::format("controller = {}\n", to_string(gains.controller));
  const auto specs = extra_gain_specs(gains.controller);
  for (std::size_t i = 0; i < specs.size(); ++i) {
    out += fmt::format("{} = {}\n", specs[i].name, gains.extra[i]);
  }
  return out;
}

}  // namespace quadtune
