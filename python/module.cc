// _quadtune: the compiled half of the Python package `quadtune` (python/quadtune/__init__.py).
// Commands run through the CLI's own command functions (python/command_call.h); gains files are
// read and written by the CLI's own reader and writer, and traces are read back from the CSV the
// command wrote, so that nothing here can disagree with the `quadtune` binary.
#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include "core/atomic_file.h"
#include "core/build_info.h"
#include "core/gains.h"
#include "io/controller_options.h"
#include "io/flight_options.h"
#include "io/json.h"
#include "io/structure_options.h"
#include "io/tune_job.h"
#include "io/usage_error.h"
#include "python/command_call.h"
#include "python/fly.h"
#include "python/gains_dict.h"
#include "python/pareto.h"
#include "python/problem.h"
#include "python/tuner.h"

namespace py = pybind11;

namespace quadtune::python {

namespace {

// The law called `name`; ValueError naming the choices.
ControllerKind controller_named(const std::string& name) {
  try {
    return parse_controller_kind(name);
  } catch (const std::invalid_argument& e) {
    throw py::value_error(e.what());
  }
}

// The law a dict of gains names under "controller" (the seed's without the key).
ControllerKind controller_of(const py::dict& d) {
  if (!d.contains("controller")) return ControllerKind::kSeed;
  const py::object value = d["controller"];
  if (!py::isinstance<py::str>(value)) {
    throw py::value_error(fmt::format("controller {}: must be one of {}",
                                      std::string(py::str(py::repr(value))),
                                      controller_kind_choices()));
  }
  return controller_named(py::cast<std::string>(value));
}

// Exactly the gains of the law the dict names (the 14 and its own), each a number; throws
// ValueError naming what is wrong, with the CLI's words for a gain of another law.
Gains gains_from_dict(const py::dict& d) {
  Gains gains = default_gains(controller_of(d));
  const std::vector<std::string_view> names = gain_names(gains.controller);
  std::vector<double> values(names.size());
  std::vector<bool> given(names.size());
  std::vector<std::pair<std::string, std::string>> structure;
  for (const auto& [key, value] : d) {
    const std::string name = py::str(key);
    if (name == "controller") continue;
    if (is_structure_key(name)) {
      // As a gains file writes it: switches as true/false, numbers in their shortest form.
      const bool flag = py::isinstance<py::bool_>(value);
      structure.emplace_back(name,
                             flag ? (py::cast<bool>(value) ? "true" : "false")
                             : py::isinstance<py::float_>(value) || py::isinstance<py::int_>(value)
                                 ? fmt::format("{}", py::cast<double>(value))
                                 : std::string(py::str(value)));
      continue;
    }
    const auto at = std::find(names.begin(), names.end(), name);
    if (at == names.end()) {
      try {
        check_gain_belongs(name, gains.controller, "the gains");
      } catch (const UsageError& e) {
        throw py::value_error(e.what());
      }
      throw py::value_error(
          fmt::format("unknown gain {}: the gains are kp kd k1..k4 lambda1..lambda4 b1..b4; {}",
                      quote(name), own_gains_sentence(gains.controller)));
    }
    const std::size_t i = static_cast<std::size_t>(at - names.begin());
    try {
      values[i] = py::cast<double>(value);
    } catch (const py::cast_error&) {
      throw py::value_error(fmt::format("gain {} = {}: must be a number", name,
                                        std::string(py::str(py::repr(value)))));
    }
    given[i] = true;
  }
  std::string missing;
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (!given[i]) missing += (missing.empty() ? "" : ", ") + std::string(names[i]);
  }
  if (!missing.empty()) {
    throw py::value_error(fmt::format("the gains lack {}: give all {} of the {} controller",
                                      missing, names.size(), to_string(gains.controller)));
  }
  try {
    set_gain_values(gains, values);
    gains.structure = structure_from_keys(structure, "the gains' structure");
    validate(gains);
  } catch (const std::invalid_argument& e) {
    throw py::value_error(e.what());
  } catch (const UsageError& e) {
    throw py::value_error(one_line(e.what()));
  }
  return gains;
}

// A trace CSV (sim/trace_csv.h) as one float64 array per column. Its numbers are in their
// shortest round-trip form, so the arrays hold the flight's doubles bit for bit.
py::dict read_trace(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw py::value_error(fmt::format("trace {} cannot be read", quote(path)));
  std::string line;
  std::vector<std::string> names;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::stringstream header(line);
    for (std::string name; std::getline(header, name, ',');) names.push_back(name);
    break;
  }
  std::vector<std::vector<double>> columns(names.size());
  for (long row = 1; std::getline(in, line); ++row) {
    const char* at = line.data();
    const char* end = at + line.size();
    for (std::size_t c = 0; c < names.size(); ++c) {
      double value = 0.0;
      const auto [next, ec] = std::from_chars(at, end, value);
      const bool separated = next == end ? c + 1 == names.size() : *next == ',';
      if (ec != std::errc() || !separated) {
        throw py::value_error(fmt::format("trace {} data row {}, column {}: not a number",
                                          quote(path), row, names[c]));
      }
      columns[c].push_back(value);
      at = next + (next == end ? 0 : 1);
    }
  }
  py::dict out;
  for (std::size_t c = 0; c < names.size(); ++c) {
    py::array_t<double> array(static_cast<py::ssize_t>(columns[c].size()));
    std::copy(columns[c].begin(), columns[c].end(), array.mutable_data());
    out[py::str(names[c])] = array;
  }
  return out;
}

std::string tune_default_out() {
  boost::any value;
  tune_cli_options().find("out", false).semantic()->apply_default(value);
  return boost::any_cast<std::string>(value);
}

// gain_names, controllers, default_gains, gain_sets, read_gains and write_gains: the laws, their
// gains and gains files.
void bind_gains(py::module_& m) {
  m.def(
      "gain_names",
      [](const std::string& controller) {
        const auto names = gain_names(controller_named(controller));
        return std::vector<std::string>(names.begin(), names.end());
      },
      py::arg("controller") = "seed",
      "The gains of a law in file order: the 14 in index order, then the law's own.");

  m.def(
      "controllers",
      [] {
        py::dict laws;
        for (const ControllerKind kind : all_controller_kinds()) {
          py::dict gains;
          for (const ExtraGainSpec& spec : extra_gain_specs(kind)) {
            py::dict d;
            d["default"] = spec.default_value;
            d["neutral"] = spec.neutral_value;
            d["lower"] = spec.lower;
            d["upper"] = spec.upper;
            d["log_scaled"] = spec.log_scaled;
            d["law"] = spec.law + 1;
            gains[py::str(std::string(spec.name))] = d;
          }
          laws[py::str(std::string(to_string(kind)))] = gains;
        }
        return laws;
      },
      "Each law of --controller -> its own gains -> default, neutral value, the tuner's bounds, "
      "log_scaled and the surface (1..4: z, roll, pitch, yaw).");

  m.def(
      "default_gains",
      [](const std::string& controller) {
        return gains_dict(default_gains(controller_named(controller)));
      },
      py::arg("controller") = "seed",
      "The published set flown by a law with its default gains, as simulate --controller flies.");

  m.def(
      "gain_sets",
      [] {
        py::dict sets;
        for (const NamedGains& s : public_gain_sets()) sets[py::str(s.name)] = gains_dict(s.gains);
        return sets;
      },
      "The named gain sets of core/gains.h: name -> the 14 gains.");

  m.def(
      "read_gains",
      [](const std::string& path) {
        try {
          return gains_dict(read_gains_file(path));
        } catch (const UsageError& e) {
          throw py::value_error(one_line(e.what()));
        }
      },
      py::arg("path"),
      "Reads a gains file as a dict: the 14 gains, and for another law than the seed's its name "
      "under 'controller' and its own gains.");

  m.def(
      "write_gains",
      [](const std::string& path, const py::dict& gains, const std::vector<std::string>& comments) {
        for (const std::string& line : comments) {
          if (line.find_first_of("\n\r") != std::string::npos) {
            throw py::value_error(fmt::format("comment {}: must be one line", quote(line)));
          }
        }
        const std::string text = format_gains_ini(gains_from_dict(gains), comments);
        py::gil_scoped_release release;
        write_file_atomically(path, text);
      },
      py::arg("path"), py::arg("gains"), py::arg("comments") = std::vector<std::string>{},
      "Writes the gains (the 14, or a law's under 'controller' with its own) as a gains file, "
      "atomically.");
}

}  // namespace

}  // namespace quadtune::python

// At global scope: the macro defines the module's C entry point.
PYBIND11_MODULE(_quadtune, m) {
  using namespace quadtune;
  using namespace quadtune::python;
  m.doc() = "The compiled half of quadtune; use the package `quadtune`.";
  m.attr("version") = kVersion;
  m.attr("revision") = kGitRevision;

  m.def(
      "run",
      [](const std::string& command, const std::vector<std::string>& args,
         const py::object& progress) {
        CommandCall call = call_command(command, args, progress);
        return py::make_tuple(call.exit_code, py::bytes(call.out), py::bytes(call.err),
                              call.callback_error, call.late_interrupt);
      },
      py::arg("command"), py::arg("args"), py::arg("progress") = py::none(),
      "Runs a quadtune command in-process: (exit code, stdout, stderr, the progress callable's "
      "exception or None, the exception of a Ctrl-C after the command had finished or None). "
      "Usage errors raise ValueError, failures RuntimeError.");

  bind_gains(m);
  m.def("read_trace", &read_trace, py::arg("path"),
        "A trace CSV as a dict of column -> float64 array.");
  m.def("tune_default_out", &tune_default_out, "tune's default output folder.");
  bind_fly(m);
  bind_problem(m);
  bind_tuner(m);
  bind_pareto(m);
}
