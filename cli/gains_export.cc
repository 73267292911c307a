#include "cli/gains_export.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "cli/json.h"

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

std::string ros_yaml(const Gains& gains, const ExportOptions& options) {
  const std::string node = options.name.empty() ? kDefaultRosNode : options.name;
  std::string out = comments(options.comment_lines, "#");
  out += fmt::format(
      "# ROS 1 parameters of node {0}: rosparam load FILE, or <rosparam command=\"load\"\n"
      "# file=\"FILE\"/> at the top of a launch file; the node reads rospy.get_param(\"~kp\").\n"
      "{0}:\n",
      node);
  if (!is_seed_law(gains)) out += fmt::format("  controller: {}\n", to_string(gains.controller));
  for (const auto& [name, value] : named_values(gains)) {
    out += fmt::format("  {}: {}\n", name, float_literal(value));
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
  return out;
}

std::string json_object(const Gains& gains) {
  JsonObject json;
  if (!is_seed_law(gains)) json.add("controller", to_string(gains.controller));
  for (const auto& [name, value] : named_values(gains)) {
    json.add_raw(std::string(name), float_literal(value));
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
  std::string out = comments(options.comment_lines, "//");
  out += fmt::format(
      "#pragma once\n\n#include \"core/gains.h\"\n\n"
      "// k, lambda and b: the z, roll, pitch and yaw laws, in that order.\n"
      "inline constexpr quadtune::Gains {}{{\n"
      "    .kp = {},\n"
      "    .kd = {},\n"
      "    .k = {{{}}},\n"
      "    .lambda = {{{}}},\n"
      "    .b = {{{}}},\n"
      "{}"
      "}};\n",
      name, float_literal(g.kp), float_literal(g.kd), four(g.k), four(g.lambda), four(g.b), law);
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
