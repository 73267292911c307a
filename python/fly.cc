#include "python/fly.h"

#include <array>
#include <string>
#include <vector>

#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include "io/cost_options.h"
#include "io/flight_json.h"
#include "io/flight_options.h"
#include "io/option_parsing.h"
#include "io/usage_error.h"
#include "sim/rollout.h"
#include "sim/trace.h"
#include "tuner/evaluator.h"

namespace py = pybind11;

namespace quadtune::python {

namespace {

// The trace kept in memory, a vector per column.
class ColumnTrace : public TraceSink {
 public:
  void record(const TraceRow& row) override {
    const std::array<double, kTraceColumns> values = trace_values(row);
    for (int c = 0; c < kTraceColumns; ++c) columns_[c].push_back(values[c]);
  }
  py::dict arrays() const {
    py::dict out;
    for (int c = 0; c < kTraceColumns; ++c) {
      py::array_t<double> a(static_cast<py::ssize_t>(columns_[c].size()));
      std::copy(columns_[c].begin(), columns_[c].end(), a.mutable_data());
      out[py::str(trace_column_names()[c])] = a;
    }
    return out;
  }

 private:
  std::array<std::vector<double>, kTraceColumns> columns_;
};

py::tuple fly_flight(const std::vector<std::string>& args, bool trace) {
  po::options_description cli("fly");
  cli.add_options()("config", text_list(), "INI file with any flight option");
  po::options_description flight;
  flight.add(flight_options()).add(cost_options());
  FlightSetup setup;
  CostWeights weights;
  try {
    const po::variables_map vm = parse_arguments(args, cli, flight);
    setup = read_flight_setup(vm);
    weights = read_cost_weights(vm);
  } catch (const UsageError& e) {
    throw py::value_error(one_line(e.what()));
  }
  const RolloutInputs inputs{setup.model,   setup.gains,  *setup.trajectory,  setup.scenario,
                             setup.options, setup.crazys, setup.plant_vehicle};
  ColumnTrace columns;
  RolloutResult result;
  {
    py::gil_scoped_release release;
    result = trace ? fly(inputs, &columns) : fly(inputs);
  }
  // Priced as simulate prices it: the nominal plant as configured, tune's scenario 0.
  const Evaluation cost = judge(setup.gains, {&result, 1}, weights, Aggregate::kMean, 1.0);
  return py::make_tuple(flight_json(setup, result, cost),
                        trace ? py::object(columns.arrays()) : py::object(py::none()));
}

}  // namespace

void bind_fly(py::module_& m) {
  m.def("fly", &fly_flight, py::arg("args"), py::arg("trace") = false,
        "Flies once in-process: (simulate --json's object as text, the trace's columns or None).");
}

}  // namespace quadtune::python
