// quadtune export: the 14 gains of a gain set or gains file as a ROS parameter file, Python
// constants, JSON or a C++ header (io/gains_export.h), on stdout or into a file.
#include <algorithm>
#include <cctype>
#include <optional>
#include <stdexcept>

#include <fmt/format.h>
#include <fmt/ostream.h>

#include "apps/quadtune/commands.h"
#include "io/flight_options.h"
#include "io/gains_export.h"
#include "io/option_parsing.h"
#include "session/run_folder.h"
#include "io/usage_error.h"
#include "core/atomic_file.h"
#include "core/build_info.h"

namespace quadtune {

namespace {

std::string set_names() {
  std::string names;
  for (const NamedGains& s : public_gain_sets()) names += (names.empty() ? "" : ", ") + s.name;
  return names;
}

// A public set by name, else a gains file.
Gains read_gain_set(const std::string& text) {
  for (const NamedGains& s : public_gain_sets()) {
    if (s.name == text) return s.gains;
  }
  try {
    Gains gains = read_gains_file(text);
    validate(gains);
    return gains;
  } catch (const std::exception& e) {
    throw UsageError(
        fmt::format("option 'gains' = {}: must be a public set ({}) or a gains file: {}",
                    quote(text), set_names(), e.what()));
  }
}

// A ROS name and a C++ identifier alike.
std::string name_problem(const std::string& token, std::string&) {
  const bool ok = !token.empty() && std::isalpha(static_cast<unsigned char>(token[0])) &&
                  std::all_of(token.begin(), token.end(), [](char c) {
                    return std::isalnum(static_cast<unsigned char>(c)) || c == '_';
                  });
  return ok ? "" : "must be a letter, then letters, digits or '_'";
}

po::options_description export_options() {
  po::options_description d("export");
  // clang-format off
  d.add_options()
    ("help,h", "show this help")
    ("gains", text()->default_value("published"),
     fmt::format("the gains: a public set ({}) or a gains file (INI with kp ... b4)",
                 set_names()).c_str())
    ("format", one_of(export_format_names()),
     "ros-yaml (ROS 1 parameters of one node), python (constants), json or cpp (a header "
     "defining a quadtune::Gains); required")
    ("name", text(name_problem),
     fmt::format("the ROS node (ros-yaml; default {}) or the C++ variable (cpp; default {})",
                 kDefaultRosNode, kDefaultCppName).c_str())
    ("out", text(), "write this file (atomically) instead of stdout")
    ("overwrite", switch_value(false), "replace the --out file if it exists (else refused)");
  // clang-format on
  return d;
}

constexpr const char* kHelp =
    "usage: quadtune export --format ros-yaml|python|json|cpp [--gains SET|FILE] [--out FILE]\n\n"
    "Writes the 14 gains where they are used: a ROS parameter file, Python constants, JSON or\n"
    "a C++ header, with a law's own gains and the controller's structure where they are not the\n"
    "seed's. Every number is the shortest that reads back to the same double.\n\n";

}  // namespace

int export_command(const CommandContext& context) {
  const po::options_description options = export_options();
  const po::variables_map vm = parse_arguments(context.args, options, po::options_description());
  if (vm.count("help")) {
    *context.out << kHelp << options << '\n';
    return 0;
  }
  if (vm.count("format") == 0) {
    throw UsageError(fmt::format("option 'format' is required: --format {}",
                                 fmt::join(export_format_names(), "|")));
  }
  ExportOptions export_options;
  export_options.format = export_format_from_name(vm["format"].as<std::string>());
  if (vm.count("name")) {
    if (export_options.format != ExportFormat::kRosYaml &&
        export_options.format != ExportFormat::kCpp) {
      throw UsageError(
          fmt::format("option 'name' with --format {}: names only the ROS node "
                      "(ros-yaml) or the C++ variable (cpp)",
                      vm["format"].as<std::string>()));
    }
    export_options.name = vm["name"].as<std::string>();
    const std::string problem = export_options.format == ExportFormat::kCpp
                                    ? cpp_variable_problem(export_options.name)
                                    : "";
    if (!problem.empty()) {
      throw UsageError(fmt::format("option 'name' = {}: {}; the C++ variable must be an identifier",
                                   quote(export_options.name), problem));
    }
  }
  if (vm.count("out")) {
    check_output_file("out", vm["out"].as<std::string>(), vm["overwrite"].as<bool>());
  }
  const std::string source = vm["gains"].as<std::string>();
  const Gains gains = read_gain_set(source);
  export_options.comment_lines = {
      fmt::format("quadtune export: gains {}, revision {}", source, kGitRevision)};
  const std::string text = export_gains(gains, export_options);

  if (vm.count("out") == 0) {
    *context.out << text;
    return 0;
  }
  const std::string out = vm["out"].as<std::string>();
  std::optional<AtomicFile> file;
  try {
    file.emplace(out);
  } catch (const std::runtime_error& e) {
    throw UsageError(fmt::format("option 'out' = {}: {}; must be a file name in a writable folder",
                                 quote(out), e.what()));
  }
  file->stream() << text;
  file->commit();  // A failure here (a full disk) is the run's, not the option's.
  return 0;
}

}  // namespace quadtune
