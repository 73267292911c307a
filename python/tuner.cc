#include "python/tuner.h"

#include <atomic>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include "core/gains.h"
#include "io/columns.h"
#include "io/tune_job.h"
#include "python/gains_dict.h"
#include "python/tune_arguments.h"
#include "tuner/evaluator.h"
#include "tuner/tune.h"

namespace py = pybind11;

namespace quadtune::python {

namespace {

// Keeps every evaluation for the history and passes the progress to the Python observer. Called
// by run_tune on the thread that called run(), with the GIL released: the progress takes the
// GIL for the observer's call; an exception from it, the observer's False, or a signal Python
// has received (Ctrl-C) stops the search between batches, and the exception is raised once the
// search has returned.
class PythonObserver : public TuneObserver {
 public:
  PythonObserver(py::object observer, long planned)
      : observer_(std::move(observer)), planned_(planned) {}

  void on_evaluation(long /*index*/, const Gains& gains, const Evaluation& evaluation) override {
    costs_.push_back(evaluation.cost);
    const std::vector<double> values = gain_values(gains);
    points_.insert(points_.end(), values.begin(), values.end());
  }

  void on_progress(long evaluations, const Evaluation& best) override {
    if (observer_.is_none() || stop_) return;
    py::gil_scoped_acquire acquire;
    try {
      const py::object answer = observer_(evaluations, planned_, best.cost);
      if (!answer.is_none() && !answer.cast<bool>()) stop_ = true;
    } catch (py::error_already_set& e) {
      error_.emplace(std::move(e));
      stop_ = true;
    }
  }

  bool stop_requested() {
    if (stop_) return true;
    py::gil_scoped_acquire acquire;
    if (PyErr_CheckSignals() != 0) {
      error_.emplace();  // Takes the pending KeyboardInterrupt (or the handler's exception).
      stop_ = true;
    }
    return stop_;
  }

  // With the GIL held: raises the observer's exception or the signal's, if any.
  void raise_if_failed() {
    if (!error_) return;
    py::error_already_set error = std::move(*error_);
    error_.reset();
    throw error;
  }

  const std::vector<double>& costs() const { return costs_; }
  const std::vector<double>& points() const { return points_; }

 private:
  py::object observer_;
  long planned_;
  bool stop_ = false;
  std::optional<py::error_already_set> error_;
  std::vector<double> costs_;
  std::vector<double> points_;  // Row-major: an evaluation's gains in file order.
};

class Tuner {
 public:
  // `args`: tune's options as words. Throws ValueError for a usage error.
  explicit Tuner(const std::vector<std::string>& args)
      : job_(tune_job_from_arguments(args,
                                     "a Tuner takes the options of the search, the flights and "
                                     "the cost (and --threads)")),
        space_(std::make_unique<SearchSpace>(search_space_of(job_))) {
    py::gil_scoped_release release;
    set_reference_scales(job_);
  }

  std::vector<std::string> names() const {
    const auto names = gain_names(job_.flight.gains.controller);
    return {names.begin(), names.end()};
  }
  // The evaluations the budget buys: rollouts over the training scenarios.
  long planned() const {
    return job_.settings.budget_rollouts / static_cast<long>(job_.problem.scenarios.size());
  }
  int threads() const { return job_.threads; }

  // Searches from the start gains; `observer(evaluations, planned, best_cost)` after each batch
  // (None: no calls), which stops the search by returning False or raising. Returns the best
  // gains, its cost and terms, the counts, the stop reasons and the history as arrays.
  py::dict run(const py::object& observer) {
    // A flag, not a mutex: the observer's call comes on the thread that holds it, and a mutex
    // locked twice by one thread is undefined behaviour.
    bool idle = false;
    if (!running_.compare_exchange_strong(idle, true)) {
      throw std::runtime_error(
          "Tuner.run is already running on this Tuner (from its observer or another thread): a "
          "Tuner runs one search at a time; give each search a Tuner of its own");
    }
    struct Done {
      std::atomic<bool>& running;
      ~Done() { running = false; }
    } done{running_};
    PythonObserver progress(observer, planned());
    TuneSettings settings = job_.settings;
    settings.stop_requested = [&progress] { return progress.stop_requested(); };
    TuneOutcome outcome;
    {
      py::gil_scoped_release release;
      // A fresh evaluator, so that every run flies what the first did.
      Evaluator evaluator(job_.problem, job_.threads);
      outcome = run_tune(evaluator, *space_, settings, progress);
    }
    progress.raise_if_failed();
    return result(outcome, progress);
  }

 private:
  py::dict result(const TuneOutcome& outcome, const PythonObserver& progress) const {
    const Evaluation& best = outcome.best;
    py::dict d;
    d["best_gains"] = gains_dict(best.gains);
    d["best_cost"] = best.cost;
    py::dict terms;
    for (const CostTermColumn& c : cost_term_columns()) {
      terms[py::str(std::string(c.name))] = best.terms.*c.term;
    }
    terms[py::str(std::string(kNominalExcessColumn))] = best.nominal_excess;
    d["best_terms"] = terms;
    d["evaluations"] = outcome.evaluations;
    d["rollouts"] = outcome.rollouts;
    d["stopped_early"] = outcome.stopped_early;
    d["search"] = stop_description(outcome.search);
    d["refine"] = outcome.refine ? py::object(py::str(stop_description(*outcome.refine)))
                                 : py::object(py::none());
    const std::size_t rows = progress.costs().size();
    const std::size_t width = names().size();
    py::array_t<double> costs(static_cast<py::ssize_t>(rows));
    std::copy(progress.costs().begin(), progress.costs().end(), costs.mutable_data());
    py::array_t<double> points({static_cast<py::ssize_t>(rows), static_cast<py::ssize_t>(width)});
    std::copy(progress.points().begin(), progress.points().end(), points.mutable_data());
    py::dict history;
    history["cost"] = costs;
    history["gains"] = points;
    d["history"] = history;
    return d;
  }

  TuneJob job_;
  std::unique_ptr<SearchSpace> space_;
  std::atomic<bool> running_ = false;
};

}  // namespace

void bind_tuner(py::module_& m) {
  py::class_<Tuner>(m, "Tuner")
      .def(py::init<const std::vector<std::string>&>(), py::arg("args"))
      .def("run", &Tuner::run, py::arg("observer") = py::none())
      .def_property_readonly("names", &Tuner::names)
      .def_property_readonly("planned", &Tuner::planned)
      .def_property_readonly("threads", &Tuner::threads);
}

}  // namespace quadtune::python
