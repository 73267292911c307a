// The gains written where they are used: a ROS parameter file, Python constants, JSON and a
// C++ initializer. Every number is written in its shortest form that reads back to the same
// double, as a floating-point literal of every one of those languages (see float_literal), so
// each format parses back to the gains bit for bit.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "core/gains.h"

namespace quadtune {

enum class ExportFormat {
  // ROS 1 parameters of one node: the node's name as the top-level key and the gains under it,
  // as `rosparam load` and a launch file's <rosparam command="load"> read them. ROS 1 because the
  // seed flew a rospy node on CrazyS, which runs on ROS 1; the node reads `~kp` ... `~b4`.
  kRosYaml,
  // Module-level constants named as the gains, the way the seed's node defines its tuning
  // parameters at the top of the script (the paper names no variables, so the names are the
  // gains').
  kPython,
  // One object with the gains as keys (and the law's name, for a law other than the seed's).
  kJson,
  // A header defining an `inline constexpr quadtune::Gains` with designated initializers: C++20,
  // as core/gains.h is (std::span, defaulted comparisons), and it says so (an #error before C++20).
  kCpp,
};

// "ros-yaml", "python", "json", "cpp", in the order of the enum.
const std::vector<std::string>& export_format_names();
// The format called `name`; throws std::invalid_argument for any other name.
ExportFormat export_format_from_name(std::string_view name);

struct ExportOptions {
  ExportFormat format = ExportFormat::kJson;
  // The ROS node (kRosYaml) or the C++ variable (kCpp); empty for the default.
  std::string name;
  // Comment lines at the top (formats with comments): where the gains came from.
  std::vector<std::string> comment_lines;
};

inline constexpr const char* kDefaultRosNode = "smc_controller";
inline constexpr const char* kDefaultCppName = "kExportedGains";

// Every format carries the law (another than the seed's) and its own gains, and the controller's
// structure when it is not the seed's (every field of ControllerStructure under its own name: a
// nested `structure` mapping under the ROS node, constants in Python, a "structure" object in
// JSON, `.structure = {...}` in C++); a set of the seed's law and structure is written as it always
// was. The ROS node's key is quoted where YAML 1.1 would read it as a boolean or null (`on`, `no`).
std::string export_gains(const Gains& gains, const ExportOptions& options);

// Why `name` (letters, digits and '_', a letter first) cannot be the exported C++ variable, or ""
// when it can: a keyword, a namespace the header uses, or a name reserved to the implementation.
std::string cpp_variable_problem(std::string_view name);

// `value` (finite) in its shortest round-trip form, always with a '.' before any exponent and a
// signed exponent: "40.0", "0.1", "1.0e-05", "-0.0". YAML 1.1 (PyYAML, rosparam) reads a number
// without a '.' as an integer or, with an exponent, as a string; Python, JSON and C++ read this
// form as the same double.
std::string float_literal(double value);

}  // namespace quadtune
