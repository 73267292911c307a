#include "python/problem.h"

#include <atomic>
#include <chrono>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include "core/gains.h"
#include "io/columns.h"
#include "io/tune_job.h"
#include "python/tune_arguments.h"
#include "tuner/evaluator.h"

namespace py = pybind11;

namespace quadtune::python {

namespace {

class Problem {
 public:
  // `args`: tune's options as words (--budget, --algo and the like are read and ignored: they
  // choose how tune searches, not what a row costs). Throws ValueError for a usage error.
  explicit Problem(const std::vector<std::string>& args)
      : job_(tune_job_from_arguments(
            args, "a Problem takes the options of the flights and the cost (and --threads)")),
        space_(std::make_unique<SearchSpace>(search_space_of(job_))) {
    py::gil_scoped_release release;
    set_reference_scales(job_);
    evaluator_ = std::make_unique<Evaluator>(job_.problem, job_.threads);
  }

  std::vector<std::string> names() const {
    const auto names = gain_names(job_.flight.gains.controller);
    return {names.begin(), names.end()};
  }
  std::vector<double> start() const { return gain_values(job_.flight.gains); }
  std::vector<double> lower() const {
    return per_gain([&](int i) { return space_->lower(i); });
  }
  std::vector<double> upper() const {
    return per_gain([&](int i) { return space_->upper(i); });
  }
  std::vector<bool> log_scaled() const {
    std::vector<bool> out;
    for (std::size_t i = 0; i < names().size(); ++i) out.push_back(space_->log_scaled(int(i)));
    return out;
  }
  int scenarios() const { return static_cast<int>(job_.problem.scenarios.size()); }
  std::vector<double> tracking_scales() const {
    return job_.problem.tracking_scales_m.empty()
               ? std::vector<double>(job_.problem.scenarios.size(),
                                     job_.problem.weights.tracking_scale_m)
               : job_.problem.tracking_scales_m;
  }
  int threads() const { return job_.threads; }
  // How long tune's Evaluator took inside the last evaluate() (s): the call's own time less the
  // binding's (quadtune bench's python_evaluate_over_native pairs the two, call by call).
  double last_evaluator_seconds() const { return last_evaluator_seconds_; }
  long evaluations() const { return next_index_; }

  // Each row of `x` (n x width, or one row of width) as a gain set of the start gains' law and
  // structure, evaluated as tune's search evaluates its candidates: the costs, or with
  // `details` a dict of arrays (the cost, its terms and the mean metrics of the flights).
  py::object evaluate(const py::array_t<double, py::array::c_style | py::array::forcecast>& x,
                      bool details) {
    const std::size_t width = names().size();
    if (!((x.ndim() == 2 && x.shape(1) == static_cast<py::ssize_t>(width)) ||
          (x.ndim() == 1 && x.shape(0) == static_cast<py::ssize_t>(width)))) {
      throw py::value_error(fmt::format(
          "evaluate: X must be n x {} (a row of the {} gains {}), or one such row; it is {}", width,
          width, fmt::join(names(), " "), shape_of(x)));
    }
    const std::size_t rows = x.ndim() == 2 ? static_cast<std::size_t>(x.shape(0)) : 1;
    std::vector<Gains> candidates(rows, job_.flight.gains);
    const double* data = x.data();
    for (std::size_t r = 0; r < rows; ++r) {
      try {
        set_gain_values(candidates[r],
                        std::vector<double>(data + r * width, data + (r + 1) * width));
        validate(candidates[r]);
      } catch (const std::invalid_argument& e) {
        throw py::value_error(fmt::format("evaluate: row {}: {}", r, e.what()));
      }
    }
    std::vector<Evaluation> results;
    {
      py::gil_scoped_release release;
      const std::unique_lock<std::mutex> lock(busy_, std::try_to_lock);
      if (!lock.owns_lock()) {
        throw std::runtime_error(
            "Problem.evaluate is already running on this Problem (from another thread): it "
            "evaluates one batch at a time; give each thread a Problem of its own, or pass all "
            "the rows in one call");
      }
      const auto begin = std::chrono::steady_clock::now();
      results = evaluator_->evaluate(candidates, next_index_);
      last_evaluator_seconds_ =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - begin).count();
      next_index_ += static_cast<long>(rows);
    }
    auto column = [&](auto value) {
      py::array_t<double> out(static_cast<py::ssize_t>(rows));
      for (std::size_t r = 0; r < rows; ++r) out.mutable_data()[r] = value(results[r]);
      return out;
    };
    if (!details) return column([](const Evaluation& e) { return e.cost; });
    py::dict d;
    d["cost"] = column([](const Evaluation& e) { return e.cost; });
    for (const CostTermColumn& c : cost_term_columns()) {
      d[py::str(std::string(c.name))] =
          column([&c](const Evaluation& e) { return e.terms.*c.term; });
    }
    d[py::str(std::string(kNominalExcessColumn))] =
        column([](const Evaluation& e) { return e.nominal_excess; });
    d["failed_flights"] = column([](const Evaluation& e) { return double(e.failed_flights); });
    d["violating_flights"] =
        column([](const Evaluation& e) { return double(e.violating_flights); });
    for (const MetricColumn& c : metric_columns()) {
      d[py::str(std::string(c.name))] = column([&c](const Evaluation& e) {
        Metrics m = e.metrics;  // The column accessors take a mutable value.
        return c.field(m);
      });
    }
    return d;
  }

 private:
  template <typename F>
  std::vector<double> per_gain(F value) const {
    std::vector<double> out;
    for (std::size_t i = 0; i < names().size(); ++i) out.push_back(value(static_cast<int>(i)));
    return out;
  }
  static std::string shape_of(const py::array& x) {
    std::vector<py::ssize_t> shape(x.shape(), x.shape() + x.ndim());
    return fmt::format("({})", fmt::join(shape, ", "));
  }

  TuneJob job_;
  std::unique_ptr<SearchSpace> space_;
  std::unique_ptr<Evaluator> evaluator_;  // Holds a reference to job_.problem.
  std::mutex busy_;
  std::atomic<long> next_index_ = 0;
  std::atomic<double> last_evaluator_seconds_ = 0.0;  // Read by `evaluations` from any thread.
};

}  // namespace

void bind_problem(py::module_& m) {
  py::class_<Problem>(m, "Problem")
      .def(py::init<const std::vector<std::string>&>(), py::arg("args"))
      .def("evaluate", &Problem::evaluate, py::arg("x"), py::arg("details") = false)
      .def_property_readonly("names", &Problem::names)
      .def_property_readonly("start", &Problem::start)
      .def_property_readonly("lower", &Problem::lower)
      .def_property_readonly("upper", &Problem::upper)
      .def_property_readonly("log_scaled", &Problem::log_scaled)
      .def_property_readonly("scenarios", &Problem::scenarios)
      .def_property_readonly("tracking_scales", &Problem::tracking_scales)
      .def_property_readonly("threads", &Problem::threads)
      .def_property_readonly("evaluations", &Problem::evaluations)
      .def_property_readonly("last_evaluator_seconds", &Problem::last_evaluator_seconds);
}

}  // namespace quadtune::python
