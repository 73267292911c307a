#include "io/gains_export.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <stdexcept>
#include <utility>
#include <variant>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "io/json.h"

namespace quadtune {

namespace {

std::string comments(const std::vector<std::string>& lines, std::string_view marker) {
  std::string out;
  for (const std::string& line : lines) out += fmt::format("{} {}\n", marker, line);
  return out;
}

// Every gain the law flies, named: the 14 for the seed's law (so its files keep their form),
// then a law's own gains after them.
std::vector<std::pair<std::string_view, double>> named_values(const Gains& gains) {
  const std::vector<std::string_view> names = gain_names(gains.controller);
  const std::vector<double> values = gain_values(gains);
  std::vector<std::pair<std::string_view, double>> out;
  for (std::size_t i = 0; i < names.size(); ++i) out.emplace_back(names[i], values[i]);
  return out;
}

bool is_seed_law(const Gains& gains) { return gains.controller == ControllerKind::kSeed; }

// A field of ControllerStructure: a number, a switch or the allocation.
using StructureValue = std::variant<double, bool, AllocationMode>;

// Every field of a structure under its name in ControllerStructure, in declaration order, for a
// set whose structure is not the seed's (the seed's sets keep the form they always had); empty
// for the seed's.
std::vector<std::pair<std::string_view, StructureValue>> structure_fields(const Gains& gains) {
  const ControllerStructure& s = gains.structure;
  if (s == seed_structure()) return {};
  // Nine fields: a field added to ControllerStructure stops this from compiling until it is
  // exported too.
  [[maybe_unused]] const auto& [f1, f2, f3, f4, f5, f6, f7, f8, f9] = s;
  return {{"max_tilt_deg", s.max_tilt_deg},
          {"thrust_priority", s.thrust_priority},
          {"max_thrust_fraction", s.max_thrust_fraction},
          {"horizontal_margin", s.horizontal_margin},
          {"allocation", s.allocation},
          {"yaw_margin", s.yaw_margin},
          {"yaw_margin_ramp_deg", s.yaw_margin_ramp_deg},
          {"drag_feedforward_per_s", s.drag_feedforward_per_s},
          {"measured_heading", s.measured_heading}};
}

// `value` as the literal of a format: numbers by float_literal, switches as `true`/`false` (or
// `True`/`False`), the allocation as its name in `quotes` (or its enumerator for C++).
std::string literal(const StructureValue& value, std::string_view true_word,
                    std::string_view false_word, std::string_view quotes) {
  if (const double* number = std::get_if<double>(&value)) return float_literal(*number);
  if (const bool* flag = std::get_if<bool>(&value)) {
    return std::string(*flag ? true_word : false_word);
  }
  return fmt::format("{1}{0}{1}", to_string(std::get<AllocationMode>(value)), quotes);
}

// YAML 1.1 (PyYAML, rosparam) reads these plain scalars as booleans or null, not as the word.
bool yaml_reads_as_other_than_text(std::string_view word) {
  static const std::vector<std::string_view> kWords = {
      "y",  "Y",    "yes",  "Yes",  "YES",   "n",     "N",     "no", "No",
      "NO", "true", "True", "TRUE", "false", "False", "FALSE", "on", "On",
      "ON", "off",  "Off",  "OFF",  "null",  "Null",  "NULL",  "~"};
  if (word.empty() || std::find(kWords.begin(), kWords.end(), word) != kWords.end()) return true;
  // A number, or the start of one (0x, .5, -1, +inf); the rest starts with a letter.
  return !std::isalpha(static_cast<unsigned char>(word[0])) && word[0] != '_';
}

std::string yaml_key(std::string_view key) {
  return yaml_reads_as_other_than_text(key) ? fmt::format("\"{}\"", key) : std::string(key);
}

// The C++ enumerator of a law, as controller_kind.h spells it.
std::string_view enumerator(ControllerKind kind) {
  switch (kind) {
    case ControllerKind::kSeed:
      return "kSeed";
    case ControllerKind::kSigmoid:
      return "kSigmoid";
    case ControllerKind::kSuperTwisting:
      return "kSuperTwisting";
    case ControllerKind::kSmooth:
      return "kSmooth";
  }
  throw std::logic_error("unhandled controller kind");
}

std::string_view enumerator(AllocationMode mode) {
  switch (mode) {
    case AllocationMode::kClamp:
      return "kClamp";
    case AllocationMode::kDesaturate:
      return "kDesaturate";
  }
  throw std::logic_error("unhandled allocation mode");
}

std::string ros_yaml(const Gains& gains, const ExportOptions& options) {
  const std::string node = options.name.empty() ? kDefaultRosNode : options.name;
  std::string out = comments(options.comment_lines, "#");
  out += fmt::format(
      "# ROS 1 parameters of node {0}: rosparam load FILE, or <rosparam command=\"load\"\n"
      "# file=\"FILE\"/> at the top of a launch file; the node reads rospy.get_param(\"~kp\").\n"
      "{1}:\n",
      node, yaml_key(node));
  if (!is_seed_law(gains)) out += fmt::format("  controller: {}\n", to_string(gains.controller));
  for (const auto& [name, value] : named_values(gains)) {
    out += fmt::format("  {}: {}\n", name, float_literal(value));
  }
  const auto structure = structure_fields(gains);
  if (!structure.empty()) out += "  structure:\n";
  for (const auto& [name, value] : structure) {
    out += fmt::format("    {}: {}\n", name, literal(value, "true", "false", ""));
  }
  return out;
}

std::string python_constants(const Gains& gains, const ExportOptions& options) {
  std::string out = comments(options.comment_lines, "#");
  out +=
      "# Tuning parameters of the sliding-mode controller: kp, kd of the x/y PD loop; k, lambda "
      "and\n# the boundary layer b of the z (1), roll (2), pitch (3) and yaw (4) laws.\n";
  if (!is_seed_law(gains)) out += fmt::format("controller = \"{}\"\n", to_string(gains.controller));
  for (const auto& [name, value] : named_values(gains)) {
    out += fmt::format("{} = {}\n", name, float_literal(value));
  }
  const auto structure = structure_fields(gains);
  if (!structure.empty()) {
    out +=
        "# The controller's structure around the laws: tilt limit (rad), thrust priority and its\n"
        "# share of the full thrust, rotor allocation, yaw margin, heading of the outer loop.\n";
  }
  for (const auto& [name, value] : structure) {
    out += fmt::format("{} = {}\n", name, literal(value, "True", "False", "\""));
  }
  return out;
}

std::string json_object(const Gains& gains) {
  JsonObject json;
  if (!is_seed_law(gains)) json.add("controller", to_string(gains.controller));
  for (const auto& [name, value] : named_values(gains)) {
    json.add_raw(std::string(name), float_literal(value));
  }
  const auto structure = structure_fields(gains);
  if (!structure.empty()) {
    JsonObject fields;
    for (const auto& [name, value] : structure) {
      fields.add_raw(std::string(name), literal(value, "true", "false", "\""));
    }
    json.add_raw("structure", fields.str(false));
  }
  return json.str() + "\n";
}

std::string cpp_header(const Gains& g, const ExportOptions& options) {
  const std::string name = options.name.empty() ? kDefaultCppName : options.name;
  auto four = [](const std::array<double, 4>& v) {
    return fmt::format("{}, {}, {}, {}", float_literal(v[0]), float_literal(v[1]),
                       float_literal(v[2]), float_literal(v[3]));
  };
  // A law's own gains, in the order of extra_gain_specs(controller), after its enumerator.
  std::string law;
  if (!is_seed_law(g)) {
    std::vector<std::string> extra;
    for (std::size_t i = 0; i < extra_gain_specs(g.controller).size(); ++i) {
      extra.push_back(float_literal(g.extra[i]));
    }
    law = fmt::format(
        "    .controller = quadtune::ControllerKind::{},\n"
        "    .extra = {{{}}},\n",
        enumerator(g.controller), fmt::join(extra, ", "));
  }
  // The structure's fields, each as ControllerStructure names it.
  std::string structure;
  for (const auto& [field, value] : structure_fields(g)) {
    const AllocationMode* mode = std::get_if<AllocationMode>(&value);
    structure += fmt::format("        .{} = {},\n", field,
                             mode ? fmt::format("quadtune::AllocationMode::{}", enumerator(*mode))
                                  : literal(value, "true", "false", ""));
  }
  if (!structure.empty()) structure = "    .structure = {\n" + structure + "    },\n";
  std::string out = comments(options.comment_lines, "//");
  out += fmt::format(
      "#pragma once\n\n"
      "// C++20: the designated initializers below, and core/gains.h, are C++20.\n"
      "#if (defined(_MSVC_LANG) ? _MSVC_LANG : __cplusplus) < 202002L\n"
      "#error \"this header needs C++20 (-std=c++20): designated initializers, core/gains.h\"\n"
      "#endif\n\n"
      "#include \"core/gains.h\"\n\n"
      "// k, lambda and b: the z, roll, pitch and yaw laws, in that order.\n"
      "inline constexpr quadtune::Gains {}{{\n"
      "    .kp = {},\n"
      "    .kd = {},\n"
      "    .k = {{{}}},\n"
      "    .lambda = {{{}}},\n"
      "    .b = {{{}}},\n"
      "{}{}"
      "}};\n",
      name, float_literal(g.kp), float_literal(g.kd), four(g.k), four(g.lambda), four(g.b), law,
      structure);
  return out;
}

}  // namespace

const std::vector<std::string>& export_format_names() {
  static const std::vector<std::string> kNames = {"ros-yaml", "python", "json", "cpp"};
  return kNames;
}

ExportFormat export_format_from_name(std::string_view name) {
  const auto& names = export_format_names();
  const auto at = std::find(names.begin(), names.end(), name);
  if (at == names.end()) {
    throw std::invalid_argument(fmt::format("unknown export format '{}'", name));
  }
  return static_cast<ExportFormat>(at - names.begin());
}

std::string cpp_variable_problem(std::string_view name) {
  static const std::vector<std::string_view> kKeywords = {
      "alignas",       "alignof",     "and",
      "and_eq",        "asm",         "auto",
      "bitand",        "bitor",       "bool",
      "break",         "case",        "catch",
      "char",          "char8_t",     "char16_t",
      "char32_t",      "class",       "compl",
      "concept",       "const",       "consteval",
      "constexpr",     "constinit",   "const_cast",
      "continue",      "co_await",    "co_return",
      "co_yield",      "decltype",    "default",
      "delete",        "do",          "double",
      "dynamic_cast",  "else",        "enum",
      "explicit",      "export",      "extern",
      "false",         "float",       "for",
      "friend",        "goto",        "if",
      "inline",        "int",         "long",
      "mutable",       "namespace",   "new",
      "noexcept",      "not",         "not_eq",
      "nullptr",       "operator",    "or",
      "or_eq",         "private",     "protected",
      "public",        "register",    "reinterpret_cast",
      "requires",      "return",      "short",
      "signed",        "sizeof",      "static",
      "static_assert", "static_cast", "struct",
      "switch",        "template",    "this",
      "thread_local",  "throw",       "true",
      "try",           "typedef",     "typeid",
      "typename",      "union",       "unsigned",
      "using",         "virtual",     "void",
      "volatile",      "wchar_t",     "while",
      "xor",           "xor_eq"};
  if (std::find(kKeywords.begin(), kKeywords.end(), name) != kKeywords.end()) {
    return "a C++ keyword";
  }
  if (name == "std" || name == "quadtune") {
    return "the name of a namespace the header uses";
  }
  if (name.find("__") != std::string_view::npos) {
    return "reserved to the C++ implementation (it holds '__')";
  }
  return "";
}

std::string float_literal(double value) {
  if (!std::isfinite(value)) {
    throw std::invalid_argument(fmt::format("{} has no literal in every export format", value));
  }
  std::string text = fmt::format("{}", value);
  const std::size_t exponent = text.find('e');
  const std::size_t mantissa_end = exponent == std::string::npos ? text.size() : exponent;
  if (text.find('.') == std::string::npos) text.insert(mantissa_end, ".0");
  return text;
}

std::string export_gains(const Gains& gains, const ExportOptions& options) {
  switch (options.format) {
    case ExportFormat::kRosYaml:
      return ros_yaml(gains, options);
    case ExportFormat::kPython:
      return python_constants(gains, options);
    case ExportFormat::kJson:
      return json_object(gains);
    case ExportFormat::kCpp:
      return cpp_header(gains, options);
  }
  throw std::logic_error("unhandled export format");
}

}  // namespace quadtune
