#include "io/structure_options.h"

#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

#include "io/usage_error.h"
#include "sim/plant_params.h"

namespace quadtune {

namespace {

constexpr double kRadPerDeg = 0.017453292519943295;

// The drag feedforward `crazys` names: 4 c_d w_hover / m, CrazyS's rotor drag coefficient
// (RotorS's model of the Crazyflie's, CrazySExtras) at the hover speed of the controller's model.
double crazys_drag_feedforward(const VehicleParams& model) {
  const double hover_speed =
      std::sqrt(model.mass_kg * model.gravity_m_s2 / (4.0 * model.thrust_coefficient));
  return 4.0 * CrazySExtras{}.rotor_drag_coefficient * hover_speed / model.mass_kg;
}

// Applies the field keys of `vm` (command line or file) to `s`; whether any was there. `model`
// resolves --drag-feedforward crazys; null (a gains file, which holds the number) refuses it.
bool apply_fields(const po::variables_map& vm, ControllerStructure& s, const VehicleParams* model) {
  bool given = false;
  if (vm.count("drag-feedforward")) {
    const std::string value = vm["drag-feedforward"].as<std::string>();
    if (value == "crazys") {
      if (model == nullptr) {
        throw UsageError("drag-feedforward = crazys: a gains file holds the number (1/s)");
      }
      s.drag_feedforward_per_s = crazys_drag_feedforward(*model);
    } else {
      s.drag_feedforward_per_s = std::stod(value);  // Checked a number by the option.
    }
    given = true;
  }
  if (vm.count("tilt-limit")) {
    s.max_tilt_deg = vm["tilt-limit"].as<double>();
    given = true;
  }
  if (vm.count("thrust-priority")) {
    s.thrust_priority = vm["thrust-priority"].as<bool>();
    given = true;
  }
  if (vm.count("thrust-budget")) {
    s.max_thrust_fraction = vm["thrust-budget"].as<double>();
    given = true;
  }
  if (vm.count("horizontal-margin")) {
    s.horizontal_margin = vm["horizontal-margin"].as<double>();
    given = true;
  }
  if (vm.count("allocation")) {
    s.allocation = parse_allocation_mode(vm["allocation"].as<std::string>());
    given = true;
  }
  if (vm.count("yaw-margin")) {
    s.yaw_margin = vm["yaw-margin"].as<double>();
    given = true;
  }
  if (vm.count("yaw-margin-ramp")) {
    s.yaw_margin_ramp_deg = vm["yaw-margin-ramp"].as<double>();
    given = true;
  }
  if (vm.count("heading")) {
    s.measured_heading = vm["heading"].as<std::string>() == "measured";
    given = true;
  }
  return given;
}

}  // namespace

po::options_description structure_options() {
  const auto drag_feedforward_check = [](const std::string& token, std::string&) {
    double v = 0.0;
    return token == "crazys" || (parse_number(token, v) && v >= 0.0 && v <= kMaxDragFeedforwardPerS)
               ? std::string()
               : fmt::format("must be 'crazys' or a number in [0, {:g}] (1/s)",
                             kMaxDragFeedforwardPerS);
  };
  po::options_description d("Controller structure (each overrides --gains' and --structure's)");
  // clang-format off
  d.add_options()
    ("structure", one_of({"seed", "flight-stack"}),
     "what stands between the laws and the rotors: seed (the seed's controller: tilt bounded by "
     "the asin clamp alone, each rotor clamped on its own) or flight-stack (the tilt command "
     "limited to acos(1 / thrust-to-weight) of the model and by thrust priority, the outer loop "
     "in the measured heading, desaturated rotor commands, yaw given up first); a gains file "
     "names its own")
    ("tilt-limit", number(Range::open_closed(0.0, 90.0)),
     "the most tilt the outer loop commands (deg), the horizontal force scaled with its direction "
     "kept; 90: none")
    ("thrust-priority", optional_switch(),
     "the outer loop tilts only as far as the thrust left after the z law's vertical demand "
     "allows: altitude first")
    ("thrust-budget", number(Range::open_closed(0.0, 1.0)),
     "the share of the model's full thrust the thrust priority may spend (default 1)")
    ("horizontal-margin", number(Range::closed_open(0.0, 1.0)),
     "thrust priority: the share of the available thrust kept for the horizontal command however "
     "much the vertical asks for (PX4's MPC_THR_XY_MARG; default 0: altitude first, always)")
    ("allocation", one_of({"clamp", "desaturate"}),
     "clamp (each rotor on its own, the seed's) or desaturate (thrust, then roll and pitch, then "
     "yaw scaled back until the rotors can give them; yaw first)")
    ("yaw-margin", number(Range::closed(0.0, 1.0)),
     "desaturation: the share of the rotors' range yaw may take above the top, paid for in "
     "thrust (default 0: yaw is given up before any thrust; PX4 keeps 0.15)")
    ("yaw-margin-ramp", number(Range::closed(0.0, 180.0)),
     "heading protection (deg): yaw gets the share |yaw error| / ramp of --yaw-margin, all of it "
     "beyond the ramp, so that it is given up first near its reference and held as it strays "
     "(default 0: the whole margin always)")
    ("drag-feedforward", text(drag_feedforward_check),
     "rotor-drag feedforward (1/s): the outer loop adds this times the reference velocity to "
     "the acceleration it asks for, the drag per unit mass the rotors meet there; crazys: "
     "CrazyS's rotor drag at the model's hover speed, 4 c_d w_hover / m (27.2 for the handout's "
     "Crazyflie); default 0: none, the seed's")
    ("heading", one_of({"reference", "measured"}),
     "the frame the outer loop turns its force into: the reference yaw's (the seed's) or the "
     "measured yaw's");
  // clang-format on
  return d;
}

bool apply_structure_options(const po::variables_map& vm, const VehicleParams& model,
                             ControllerStructure& s) {
  bool given = false;
  if (vm.count("structure")) {
    const bool seed = vm["structure"].as<std::string>() == "seed";
    const double tilt = sustainable_tilt_rad(model);
    if (!seed && !vm.count("tilt-limit") && !(tilt > 0.0)) {
      throw UsageError(fmt::format(
          "option 'structure' = 'flight-stack': the controller's model cannot hold its weight at "
          "full thrust (thrust-to-weight {:.3g}), so the flight stack has no sustainable tilt to "
          "limit its command to; give --tilt-limit or a model that can fly",
          thrust_to_weight(model)));
    }
    s = seed ? seed_structure() : flight_stack_structure(tilt / kRadPerDeg);
    given = true;
  }
  if (apply_fields(vm, s, &model)) given = true;
  try {
    validate(s);
  } catch (const std::invalid_argument& e) {
    throw UsageError(e.what());
  }
  return given;
}

ControllerStructure read_structure_from_file(const po::variables_map& vm, const std::string& path) {
  if (vm.count("structure")) {
    throw UsageError(fmt::format(
        "gains file {}: 'structure' is a command-line shorthand; a gains file gives the fields "
        "(tilt-limit, thrust-priority, thrust-budget, horizontal-margin, allocation, yaw-margin, "
        "yaw-margin-ramp, drag-feedforward, heading)",
        quote(path)));
  }
  ControllerStructure s = seed_structure();
  apply_fields(vm, s, nullptr);
  try {
    validate(s);
  } catch (const std::invalid_argument& e) {
    throw UsageError(fmt::format("gains file {}: {}", quote(path), e.what()));
  }
  return s;
}

std::string seed_structure_arguments(const po::variables_map& vm) {
  std::string out = "--structure seed";
  for (const auto& [key, value] : structure_field_values(seed_structure())) {
    if (vm.count(key)) out += fmt::format(" --{} {}", key, value);
  }
  return out;
}

std::vector<std::pair<std::string, std::string>> structure_field_values(
    const ControllerStructure& s) {
  const auto number = [](double value) { return fmt::format("{}", value); };
  return {{"tilt-limit", number(s.max_tilt_deg)},
          {"thrust-priority", s.thrust_priority ? "true" : "false"},
          {"thrust-budget", number(s.max_thrust_fraction)},
          {"horizontal-margin", number(s.horizontal_margin)},
          {"allocation", std::string(to_string(s.allocation))},
          {"yaw-margin", number(s.yaw_margin)},
          {"yaw-margin-ramp", number(s.yaw_margin_ramp_deg)},
          {"drag-feedforward", number(s.drag_feedforward_per_s)},
          {"heading", s.measured_heading ? "measured" : "reference"}};
}

std::vector<std::pair<std::string, std::string>> structure_keys(const ControllerStructure& s) {
  // Shortest round-trip text: two values are equal exactly when their texts are.
  const auto seed = structure_field_values(seed_structure());
  const auto fields = structure_field_values(s);
  std::vector<std::pair<std::string, std::string>> keys;
  for (std::size_t i = 0; i < fields.size(); ++i) {
    if (fields[i].second != seed[i].second) keys.push_back(fields[i]);
  }
  return keys;
}

std::string format_structure_ini(const ControllerStructure& s) {
  std::string out;
  for (const auto& [key, value] : structure_keys(s)) out += fmt::format("{} = {}\n", key, value);
  return out;
}

bool is_structure_key(const std::string& key) {
  return key != "structure" && structure_options().find_nothrow(key, false) != nullptr;
}

ControllerStructure structure_from_keys(
    const std::vector<std::pair<std::string, std::string>>& keys, const std::string& where) {
  std::string text;
  for (const auto& [key, value] : keys) text += fmt::format("{} = {}\n", key, value);
  po::variables_map vm;
  parse_config_text(text, where, structure_options(), vm);
  return read_structure_from_file(vm, where);
}

}  // namespace quadtune
