#include "io/plant_file.h"

#include <map>
#include <stdexcept>

#include <fmt/format.h>

#include "io/option_parsing.h"
#include "io/usage_error.h"

namespace quadtune {

// The presets' texts (plant_presets.cc, generated from plants/*.ini by io/CMakeLists.txt).
const std::vector<std::pair<std::string, std::string>>& plant_preset_sources();

namespace {

// One numeric key: where its value lives and what it may be.
struct PlantKey {
  const char* name;
  const char* help;
  Range range;
  bool rigid_body_only;
  double* (*field)(PlantDescription&);
  // A file may leave it out: the field keeps its default, a term that is then off (a key added
  // after plant files were written, whose absence means what those files meant).
  bool optional = false;
};

const std::vector<PlantKey>& plant_keys() {
  const Range positive = Range::above(0.0);
  const Range non_negative = Range::at_least(0.0);
  static const std::vector<PlantKey> keys = {
      {"mass", "kg", positive, false, [](PlantDescription& p) { return &p.vehicle.mass_kg; }},
      {"inertia-xx", "kg m^2", positive, false,
       [](PlantDescription& p) { return &p.vehicle.inertia_xx_kg_m2; }},
      {"inertia-yy", "kg m^2", positive, false,
       [](PlantDescription& p) { return &p.vehicle.inertia_yy_kg_m2; }},
      {"inertia-zz", "kg m^2", positive, false,
       [](PlantDescription& p) { return &p.vehicle.inertia_zz_kg_m2; }},
      {"arm-length", "m", positive, false,
       [](PlantDescription& p) { return &p.vehicle.arm_length_m; }},
      {"rotor-inertia", "kg m^2", positive, false,
       [](PlantDescription& p) { return &p.vehicle.rotor_inertia_kg_m2; }},
      {"thrust-coefficient", "kF, N s^2", positive, false,
       [](PlantDescription& p) { return &p.vehicle.thrust_coefficient; }},
      {"moment-coefficient", "kM, m", positive, false,
       [](PlantDescription& p) { return &p.vehicle.moment_coefficient_m; }},
      {"min-rotor-speed", "rad/s", non_negative, false,
       [](PlantDescription& p) { return &p.vehicle.min_rotor_speed_rad_s; }},
      {"max-rotor-speed", "rad/s", positive, false,
       [](PlantDescription& p) { return &p.vehicle.max_rotor_speed_rad_s; }},
      {"gravity", "m/s^2", positive, false,
       [](PlantDescription& p) { return &p.vehicle.gravity_m_s2; }},
      {"motor-time-constant-up", "s", positive, true,
       [](PlantDescription& p) { return &p.crazys.motor_time_constant_up_s; }},
      {"motor-time-constant-down", "s", positive, true,
       [](PlantDescription& p) { return &p.crazys.motor_time_constant_down_s; }},
      {"rotor-drag-coefficient", "c_d, N s^2/m", non_negative, true,
       [](PlantDescription& p) { return &p.crazys.rotor_drag_coefficient; }},
      {"rolling-moment-coefficient", "c_r, N s^2", non_negative, true,
       [](PlantDescription& p) { return &p.crazys.rolling_moment_coefficient; }},
      {"inflow-drag-coefficient", "k_z, N s^2/m (default 0)", non_negative, true,
       [](PlantDescription& p) { return &p.crazys.inflow_drag_coefficient; }, true},
      {"rotor-height", "m", Range::closed(-1.0, 1.0), true,
       [](PlantDescription& p) { return &p.crazys.rotor_height_m; }},
  };
  return keys;
}

po::options_description plant_file_options() {
  po::options_description d("Plant file");
  d.add_options()("dynamics", one_of({"rigid-body", "design"}),
                  "rigid-body (the CrazyS plant) or design (eqs 1-6)");
  for (const PlantKey& key : plant_keys()) d.add_options()(key.name, number(key.range), key.help);
  return d;
}

// Every key the dynamics takes, none it does not; then the values' joint checks.
PlantDescription describe_plant(const po::variables_map& vm, const std::string& where) {
  PlantDescription plant;
  plant.name = where;
  if (vm.count("dynamics") == 0) {
    throw UsageError(fmt::format("{} lacks 'dynamics': must be 'rigid-body' or 'design'", where));
  }
  plant.dynamics =
      vm["dynamics"].as<std::string>() == "design" ? PlantKind::kDesign : PlantKind::kCrazyS;
  const bool rigid_body = plant.dynamics == PlantKind::kCrazyS;
  std::string missing;
  for (const PlantKey& key : plant_keys()) {
    const bool wanted = rigid_body || !key.rigid_body_only;
    if (vm.count(key.name) == 0) {
      if (wanted && !key.optional) missing += (missing.empty() ? "" : ", ") + std::string(key.name);
      continue;
    }
    if (!wanted) {
      throw UsageError(fmt::format(
          "{}: key '{}' does not apply to dynamics = design (instant motors, no rotor drag, no "
          "rotor height): remove it, or use dynamics = rigid-body",
          where, key.name));
    }
    *key.field(plant) = vm[key.name].as<double>();
  }
  if (!missing.empty()) {
    throw UsageError(fmt::format("{} lacks {}: a plant file with dynamics = {} gives every one",
                                 where, missing, plant_dynamics_name(plant.dynamics)));
  }
  if (rigid_body) plant.crazys.gravity_m_s2 = plant.vehicle.gravity_m_s2;
  try {
    validate(plant.vehicle);
    validate(plant.crazys);
  } catch (const std::invalid_argument& e) {
    throw UsageError(fmt::format("{}: {}", where, e.what()));
  }
  return plant;
}

}  // namespace

std::string_view plant_dynamics_name(PlantKind kind) {
  return kind == PlantKind::kDesign ? "design" : "rigid-body";
}

const std::vector<std::string>& plant_preset_names() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> out;
    for (const auto& [name, text] : plant_preset_sources()) out.push_back(name);
    return out;
  }();
  return names;
}

const std::string& plant_preset_text(const std::string& name) {
  for (const auto& [preset, text] : plant_preset_sources()) {
    if (preset == name) return text;
  }
  throw UsageError(fmt::format("plant preset '{}' does not exist: must be one of {}", name,
                               fmt::join(plant_preset_names(), ", ")));
}

PlantDescription plant_preset(const std::string& name) {
  const std::string where = fmt::format("plant preset '{}'", name);
  po::variables_map vm;
  parse_config_text(plant_preset_text(name), where, plant_file_options(), vm);
  PlantDescription plant = describe_plant(vm, where);
  plant.name = name;
  return plant;
}

PlantDescription parse_plant_text(const std::string& text, const std::string& where) {
  po::variables_map vm;
  parse_config_text(text, where, plant_file_options(), vm);
  return describe_plant(vm, where);
}

PlantDescription read_plant_file(const std::string& path) {
  po::variables_map vm;
  parse_config_file(path, plant_file_options(), vm, "plant file");
  return describe_plant(vm, fmt::format("plant file {}", quote(path)));
}

VehicleParams read_model_file(const std::string& path) {
  const std::string where = fmt::format("model file {}", quote(path));
  po::variables_map vm;
  parse_config_file(path, plant_file_options(), vm, "model file");
  PlantDescription model;
  std::string missing;
  for (const PlantKey& key : plant_keys()) {
    if (key.rigid_body_only) continue;  // The plant's alone; read (checked) and not used.
    if (vm.count(key.name) == 0) {
      missing += (missing.empty() ? "" : ", ") + std::string(key.name);
    } else {
      *key.field(model) = vm[key.name].as<double>();
    }
  }
  if (!missing.empty()) {
    throw UsageError(fmt::format(
        "{} lacks {}: a model file gives mass, inertia-xx/yy/zz, arm-length, rotor-inertia, "
        "thrust-coefficient, moment-coefficient, min/max-rotor-speed and gravity (a plant file "
        "does)",
        where, missing));
  }
  try {
    validate(model.vehicle);
  } catch (const std::invalid_argument& e) {
    throw UsageError(fmt::format("{}: {}", where, e.what()));
  }
  return model.vehicle;
}

std::string format_plant_ini(const PlantDescription& plant,
                             const std::vector<std::string>& comment_lines) {
  std::string out;
  for (const std::string& line : comment_lines) out += "# " + line + "\n";
  out += fmt::format("dynamics = {}\n", plant_dynamics_name(plant.dynamics));
  PlantDescription copy = plant;
  for (const PlantKey& key : plant_keys()) {
    if (key.rigid_body_only && plant.dynamics == PlantKind::kDesign) continue;
    out += fmt::format("{} = {}\n", key.name, *key.field(copy));
  }
  return out;
}

}  // namespace quadtune
