#include "io/gain_options.h"

#include <array>

#include <fmt/format.h>

#include "io/config_files.h"
#include "io/controller_options.h"
#include "io/option_values.h"
#include "io/structure_options.h"
#include "io/usage_error.h"

namespace quadtune {

po::options_description gain_options() {
  po::options_description d("Gains (each overrides --gains)");
  for (const std::string_view name : gain_names()) {
    const bool boundary_layer = name[0] == 'b';
    d.add_options()(std::string(name).c_str(),
                    number(boundary_layer ? Range::above(0.0) : Range::at_least(0.0)),
                    fmt::format("gain {}", name).c_str());
  }
  std::vector<std::string> controllers;
  for (const ControllerKind kind : all_controller_kinds())
    controllers.emplace_back(to_string(kind));
  d.add_options()("controller", one_of(controllers),
                  "the law on the four surfaces: seed (the default: eqs 10-13), sigmoid (the "
                  "seed's section VII law), super-twisting, smooth (a smooth saturation); a gains "
                  "file names its own, which must be this one");
  d.add(extra_gain_options());
  d.add(structure_options());
  return d;
}

Gains read_gains_file(const std::string& path) {
  po::variables_map vm;
  parse_config_file(path, gain_options(), vm, "gains file");
  std::array<double, kGainCount> values{};
  std::string missing;
  for (int i = 0; i < kGainCount; ++i) {
    const std::string name(gain_names()[i]);
    if (vm.count(name) == 0) {
      missing += (missing.empty() ? "" : ", ") + name;
    } else {
      values[i] = vm[name].as<double>();
    }
  }
  if (!missing.empty()) {
    throw UsageError(fmt::format("gains file {} lacks {}: a gains file gives all 14 gains",
                                 quote(path), missing));
  }
  Gains gains = Gains::from_array(values);
  read_extra_gains_from_file(vm, path, gains);
  gains.structure = read_structure_from_file(vm, path);
  return gains;
}

std::string format_gains_ini(const Gains& gains, const std::vector<std::string>& comment_lines) {
  std::string out;
  for (const std::string& line : comment_lines) out += "# " + line + "\n";
  const auto values = gains.to_array();
  for (int i = 0; i < kGainCount; ++i) out += fmt::format("{} = {}\n", gain_names()[i], values[i]);
  return out + format_extra_gains_ini(gains) + format_structure_ini(gains.structure);
}

std::string published_set_arguments(const po::variables_map& vm) {
  std::string undo;
  if (vm.count("controller")) undo += " --controller seed";
  const auto values = published_gains().to_array();
  for (int i = 0; i < kGainCount; ++i) {
    const std::string name(gain_names()[i]);
    if (vm.count(name)) undo += fmt::format(" --{} {}", name, values[i]);
  }
  bool structure_given = vm.count("structure") != 0;
  for (const auto& [key, value] : structure_field_values(seed_structure())) {
    structure_given = structure_given || vm.count(key) != 0;
  }
  if (structure_given) undo += fmt::format(" {}", seed_structure_arguments(vm));
  return undo.empty() ? "" : "--gains published" + undo;
}

}  // namespace quadtune
