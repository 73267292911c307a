// Plants as data: every parameter of a simulated plant as `key = value` lines, read like every
// other input (io/config_files.h: unknown, repeated or out-of-range keys are errors naming the
// file and the line), and the shipped presets (plants/*.ini, compiled into the binary so that an
// installed quadtune has them too; they are also installed under share/quadtune/plants).
//
// Keys (SI units):
//   dynamics                    rigid-body (the CrazyS plant: motor lag, rotor drag, ground) or
//                               design (the seed's eqs 1-6: instant motors, no drag, no ground)
//   mass                        kg
//   inertia-xx, -yy, -zz        principal moments about the body axes, kg m^2
//   arm-length                  centre of mass to each rotor axis, m
//   rotor-inertia               one rotor about its spin axis, kg m^2 (the gyroscopic term)
//   thrust-coefficient          kF: thrust = kF w^2, N s^2
//   moment-coefficient          kM: yaw torque = kM kF w^2, m
//   min-rotor-speed, max-rotor-speed   rad/s
//   gravity                     m/s^2
// and for rigid-body dynamics only (an error with design dynamics, which has none of them):
//   motor-time-constant-up, motor-time-constant-down   first-order motor lag, s
//   rotor-drag-coefficient      c_d: F = -|w| c_d v_perp per rotor, N s^2 / m
//   rolling-moment-coefficient  c_r: M = -|w| c_r v_perp per rotor, N s^2
//   inflow-drag-coefficient     k_z: F_z = -|w| k_z v_z per rotor along its axis, v_z the
//                               rotor's air-relative velocity along it, N s^2 / m (RotorPy's
//                               kg/rad); optional, default 0 (no such term, as in CrazyS)
//   rotor-height                rotor plane above the centre of mass, m
// A plant file gives every key its dynamics takes, each once (inflow-drag-coefficient may be left
// out).
//
// A model file (the controller's model of the vehicle, --model-file) is a plant file or just its
// model keys (the first list without `dynamics`); the controller reads mass, inertia, arm,
// rotor inertia, kF, kM, the rotor speed limits and gravity from it.
#pragma once

#include <string>
#include <vector>

#include "core/vehicle.h"
#include "sim/plant_params.h"
#include "sim/rollout.h"

namespace quadtune {

struct PlantDescription {
  std::string name;  // The preset's name, or "file 'PATH'".
  PlantKind dynamics = PlantKind::kCrazyS;
  VehicleParams vehicle;  // The plant's own vehicle, before any mismatch.
  CrazySExtras crazys;    // Rigid-body dynamics only (design: the defaults, unused).
};

// "rigid-body" or "design": the word of a plant file's `dynamics` key.
std::string_view plant_dynamics_name(PlantKind kind);

// The shipped presets, the default first: crazys, design, crazyflie, crazys-multibody.
const std::vector<std::string>& plant_preset_names();
// The text of a shipped preset, as plants/NAME.ini holds it; throws UsageError for another name.
const std::string& plant_preset_text(const std::string& name);
PlantDescription plant_preset(const std::string& name);

// Reads a plant file; throws UsageError naming the file, the line or key, and what is allowed.
PlantDescription read_plant_file(const std::string& path);
// The same on text in memory; `where` names it in messages ("plant file 'x.ini'").
PlantDescription parse_plant_text(const std::string& text, const std::string& where);

// Reads a model file (a plant file, or its model keys alone); throws UsageError.
VehicleParams read_model_file(const std::string& path);

// `plant` as a plant file (every key its dynamics takes, numbers in their shortest round-trip
// form), under `comment_lines` as '#' lines: read back by parse_plant_text to the same values.
std::string format_plant_ini(const PlantDescription& plant,
                             const std::vector<std::string>& comment_lines);

}  // namespace quadtune
