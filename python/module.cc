// _quadtune: the compiled half of the Python package `quadtune` (python/quadtune/__init__.py).
// Commands run through the CLI's own command functions (python/command_call.h); gains files are
// read and written by the CLI's own reader and writer, and traces are read back from the CSV the
// command wrote, so that nothing here can disagree with the `quadtune` binary.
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

#include "cli/flight_options.h"
#include "cli/tune_job.h"
#include "cli/usage_error.h"
#include "core/atomic_file.h"
#include "core/build_info.h"
#include "core/gains.h"
#include "python/command_call.h"

namespace py = pybind11;

namespace quadtune::python {

namespace {

py::dict gains_dict(const Gains& gains) {
  py::dict d;
  const auto values = gains.to_array();
  for (int i = 0; i < kGainCount; ++i) d[py::str(std::string(gain_names()[i]))] = values[i];
  return d;
}

// Exactly the 14 gains, each a number; throws ValueError naming what is wrong.
Gains gains_from_dict(const py::dict& d) {
  std::array<double, kGainCount> values{};
  std::array<bool, kGainCount> given{};
  for (const auto& [key, value] : d) {
    const std::string name = py::str(key);
    const int i = gain_index(name);
    if (i < 0) {
      throw py::value_error(fmt::format(
          "unknown gain {}: the gains are kp kd k1..k4 lambda1..lambda4 b1..b4", quote(name)));
    }
    try {
      values[i] = py::cast<double>(value);
    } catch (const py::cast_error&) {
      throw py::value_error(fmt::format("gain {} = {}: must be a number", name,
                                        std::string(py::str(py::repr(value)))));
    }
    given[i] = true;
  }
  std::string missing;
  for (int i = 0; i < kGainCount; ++i) {
    if (!given[i]) missing += (missing.empty() ? "" : ", ") + std::string(gain_names()[i]);
  }
  if (!missing.empty()) throw py::value_error("the gains lack " + missing + ": give all 14");
  const Gains gains = Gains::from_array(values);
  try {
    validate(gains);
  } catch (const std::invalid_argument& e) {
    throw py::value_error(e.what());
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
                              call.callback_error);
      },
      py::arg("command"), py::arg("args"), py::arg("progress") = py::none(),
      "Runs a quadtune command in-process: (exit code, stdout, stderr, the progress callable's "
      "exception or None). Usage errors raise ValueError, failures RuntimeError.");

  m.def(
      "gain_names",
      [] {
        std::vector<std::string> names(gain_names().begin(), gain_names().end());
        return names;
      },
      "The 14 gain names in index order.");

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
      py::arg("path"), "Reads a gains file (the 14 keys kp ... b4) as a dict.");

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
      "Writes the 14 gains as a gains file, atomically.");

  m.def("read_trace", &read_trace, py::arg("path"),
        "A trace CSV as a dict of column -> float64 array.");
  m.def("tune_default_out", &tune_default_out, "tune's default output folder.");
}
