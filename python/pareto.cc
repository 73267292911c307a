#include "python/pareto.h"

#include <atomic>
#include <cstdint>
#include <limits>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include "core/gains.h"
#include "pareto/gain_front.h"
#include "pareto/gain_search.h"
#include "python/pareto_arguments.h"
#include "python/tune_arguments.h"
#include "tuner/evaluator.h"

namespace py = pybind11;

namespace quadtune::python {

namespace {

// The state after the initial population (generation 0) or after a generation.
struct GenerationRow {
  int generation = 0;
  long evaluations = 0;
  double hypervolume = 0.0;  // NaN past the objectives hypervolume_by_generation allows.
  long front_size = 0;
};

// Keeps every record and the front as `quadtune pareto` keeps them (FrontState), and passes the
// end of each generation to the Python observer. Called by run_gain_search on the thread that
// called run(), with the GIL released: the observer's call takes the GIL; its answer False (as
// Tuner's observer), an exception from it, or a signal Python has received (Ctrl-C) stops the
// search before the next generation, and the exception is raised once the search has returned.
class ParetoRecorder {
 public:
  ParetoRecorder(py::object observer, const ParetoJob& job)
      : observer_(std::move(observer)), job_(job) {}

  void add_batch(const std::vector<ParetoRecord>& batch) {
    all_.insert(all_.end(), batch.begin(), batch.end());
    front_.add(batch);
  }

  void end_generation(int done, const MooResult& now) {
    const double hypervolume = hypervolume_by_generation(job_.objectives.size())
                                   ? front_.hypervolume(job_.reference)
                                   : std::numeric_limits<double>::quiet_NaN();
    const long front_size = static_cast<long>(front_.records.size());
    history_.push_back({done, now.evaluations, hypervolume, front_size});
    if (observer_.is_none() || stop_) return;
    py::gil_scoped_acquire acquire;
    try {
      const py::object answer = observer_(done, now.evaluations, hypervolume, front_size);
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

  const std::vector<ParetoRecord>& all() const { return all_; }
  const FrontState& front() const { return front_; }
  const std::vector<GenerationRow>& history() const { return history_; }

 private:
  py::object observer_;
  const ParetoJob& job_;
  bool stop_ = false;
  std::optional<py::error_already_set> error_;
  std::vector<ParetoRecord> all_;  // Every evaluation, in index order.
  FrontState front_;
  std::vector<GenerationRow> history_;
};

template <typename T>
py::array_t<T> column(const std::vector<T>& values) {
  py::array_t<T> out(static_cast<py::ssize_t>(values.size()));
  std::copy(values.begin(), values.end(), out.mutable_data());
  return out;
}

// `rows` x `width` doubles, row-major.
py::array_t<double> matrix(const std::vector<double>& values, std::size_t rows, std::size_t width) {
  py::array_t<double> out({static_cast<py::ssize_t>(rows), static_cast<py::ssize_t>(width)});
  std::copy(values.begin(), values.end(), out.mutable_data());
  return out;
}

// The records as all.csv and front.csv hold them, a column per key, a row per record.
py::dict record_table(const std::vector<const ParetoRecord*>& records, std::size_t objectives,
                      std::size_t width) {
  std::vector<std::int64_t> index, generation, failed, violating;
  std::vector<bool> feasible;
  std::vector<std::string> feasibility;
  std::vector<double> fitness, values, gains;
  for (const ParetoRecord* r : records) {
    const GainPoint& p = r->point;
    index.push_back(p.index);
    generation.push_back(r->generation);
    const Feasibility f = quadtune::feasibility(p.evaluation);
    feasibility.emplace_back(to_string(f));
    feasible.push_back(f == Feasibility::kFeasible);
    failed.push_back(p.evaluation.failed_flights);
    violating.push_back(p.evaluation.violating_flights);
    fitness.insert(fitness.end(), p.fitness.begin(), p.fitness.end());
    values.insert(values.end(), p.values.begin(), p.values.end());
    const std::vector<double> g = gain_values(p.evaluation.gains);
    gains.insert(gains.end(), g.begin(), g.end());
  }
  py::array_t<bool> feasible_column(static_cast<py::ssize_t>(feasible.size()));
  std::copy(feasible.begin(), feasible.end(), feasible_column.mutable_data());
  py::dict d;
  d["index"] = column(index);
  d["generation"] = column(generation);
  d["feasibility"] = feasibility;
  d["feasible"] = feasible_column;
  d["failed_flights"] = column(failed);
  d["violating_flights"] = column(violating);
  d["objectives"] = matrix(values, records.size(), objectives);
  d["fitness"] = matrix(fitness, records.size(), objectives);
  d["gains"] = matrix(gains, records.size(), width);
  return d;
}

constexpr const char* kTakes =
    "a Pareto takes the options of the search, the flights and the objectives (and --threads)";

class Pareto {
 public:
  // `args`: pareto's options as words. Throws ValueError for a usage error.
  explicit Pareto(const std::vector<std::string>& args)
      : job_(pareto_job_from_arguments(args, kTakes)),
        space_(std::make_unique<SearchSpace>(search_space_of(job_.base))) {}

  std::vector<std::string> names() const {
    const auto names = gain_names(job_.base.flight.gains.controller);
    return {names.begin(), names.end()};
  }
  std::vector<std::string> objectives() const {
    std::vector<std::string> out;
    for (const GainObjective o : job_.objectives) out.emplace_back(to_string(o));
    return out;
  }
  // Where all.csv and front.csv hold each objective's value.
  std::vector<std::string> objective_columns() const {
    std::vector<std::string> out;
    for (const GainObjective o : job_.objectives) out.push_back(objective_column(o));
    return out;
  }
  long planned() const { return planned_evaluations(job_.search); }
  int generations() const { return job_.search.generations; }
  int population() const { return job_.search.population; }
  std::vector<double> reference() const { return job_.reference; }
  int threads() const { return job_.base.threads; }

  // Searches from the start gains; `observer(generations, evaluations, hypervolume, front_size)`
  // after the initial population and each generation (None: no calls), which stops the search by
  // returning False (None or True go on) or raising. Returns the front, every evaluation, the
  // history and the counts.
  py::dict run(const py::object& observer) {
    bool idle = false;
    if (!running_.compare_exchange_strong(idle, true)) {
      throw std::runtime_error(
          "Pareto.run is already running on this Pareto (from its observer or another thread): a "
          "Pareto runs one search at a time; give each search a Pareto of its own");
    }
    struct Done {
      std::atomic<bool>& running;
      ~Done() { running = false; }
    } done{running_};
    ParetoRecorder recorder(observer, job_);
    MooSettings settings = job_.search;
    settings.stop_requested = [&recorder] { return recorder.stop_requested(); };
    MooResult outcome;
    {
      py::gil_scoped_release release;
      // A fresh evaluator, so that every run flies what the first did.
      Evaluator evaluator(job_.base.problem, job_.base.threads);
      outcome = run_gain_search(
          evaluator, *space_, job_.objectives, settings,
          [&recorder](const std::vector<ParetoRecord>& batch) { recorder.add_batch(batch); },
          [&recorder](int generation, const MooResult& now) {
            recorder.end_generation(generation, now);
          });
    }
    recorder.raise_if_failed();
    return result(outcome, recorder);
  }

 private:
  py::dict result(const MooResult& outcome, const ParetoRecorder& recorder) const {
    const std::size_t m = job_.objectives.size();
    const std::size_t width = names().size();
    std::vector<const ParetoRecord*> all;
    for (const ParetoRecord& r : recorder.all()) all.push_back(&r);
    const long scenarios = static_cast<long>(job_.base.problem.scenarios.size());
    std::vector<std::int64_t> generation, evaluations, rollouts, front_size;
    std::vector<double> hypervolume;
    for (const GenerationRow& row : recorder.history()) {
      generation.push_back(row.generation);
      evaluations.push_back(row.evaluations);
      rollouts.push_back(row.evaluations * scenarios);
      hypervolume.push_back(row.hypervolume);
      front_size.push_back(row.front_size);
    }
    py::dict history;
    history["generation"] = column(generation);
    history["evaluations"] = column(evaluations);
    history["rollouts"] = column(rollouts);
    history["hypervolume"] = column(hypervolume);
    history["front_size"] = column(front_size);
    py::dict d;
    d["gain_names"] = names();
    d["objective_names"] = objectives();
    d["front"] = record_table(recorder.front().front(), m, width);
    d["all"] = record_table(all, m, width);
    d["hypervolume"] = recorder.front().hypervolume(job_.reference);
    d["history"] = history;
    d["evaluations"] = outcome.evaluations;
    d["rollouts"] = outcome.evaluations * scenarios;
    // The last generation the observer heard of, as summary.json's "generations" (for
    // weighted-cmaes, its CMA-ES batches less the first).
    d["generations"] = recorder.history().empty() ? 0 : recorder.history().back().generation;
    d["stopped_early"] = outcome.stopped_early;
    return d;
  }

  ParetoJob job_;
  std::unique_ptr<SearchSpace> space_;
  std::atomic<bool> running_ = false;
};

}  // namespace

void bind_pareto(py::module_& m) {
  py::class_<Pareto>(m, "Pareto")
      .def(py::init<const std::vector<std::string>&>(), py::arg("args"))
      .def("run", &Pareto::run, py::arg("observer") = py::none())
      .def_property_readonly("names", &Pareto::names)
      .def_property_readonly("objectives", &Pareto::objectives)
      .def_property_readonly("objective_columns", &Pareto::objective_columns)
      .def_property_readonly("planned", &Pareto::planned)
      .def_property_readonly("generations", &Pareto::generations)
      .def_property_readonly("population", &Pareto::population)
      .def_property_readonly("reference", &Pareto::reference)
      .def_property_readonly("threads", &Pareto::threads);
}

}  // namespace quadtune::python
