#include "io/tune_preset.h"

#include <fmt/format.h>

#include "io/usage_error.h"

namespace quadtune {

// io/tune_presets.cc.in: each preset's name and text.
const std::vector<std::pair<std::string, std::string>>& tune_preset_sources();

std::vector<std::string> tune_preset_names() {
  std::vector<std::string> names;
  for (const auto& [name, text] : tune_preset_sources()) names.push_back(name);
  return names;
}

po::options_description tune_preset_options() {
  po::options_description d("Preset");
  const std::vector<std::string> names = tune_preset_names();
  d.add_options()("preset", one_of(names)->default_value(names.front()),
                  "a named set of option values beneath the command line and --config files: "
                  "robust (the default: the flight stack's structure, training over trajectory "
                  "families on a wide box of plants, survival-first validation on held-out "
                  "plants, trajectories and a wider box) or handout (the earlier default: the "
                  "seed's structure, the handout flight alone); presets/*.ini hold them");
  return d;
}

void apply_tune_preset(po::variables_map& vm, const po::options_description& configurable) {
  const std::string name = vm["preset"].as<std::string>();
  for (const auto& [preset, text] : tune_preset_sources()) {
    if (preset != name) continue;
    // Keys already given win: po::store leaves their values and replaces defaulted ones.
    parse_config_text(text, fmt::format("preset {}", quote(name)), configurable, vm);
    po::notify(vm);
    return;
  }
  throw UsageError(fmt::format("option 'preset' = {}: not a preset", quote(name)));
}

}  // namespace quadtune
