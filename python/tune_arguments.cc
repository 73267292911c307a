#include "python/tune_arguments.h"

#include <fmt/format.h>
#include <pybind11/pybind11.h>

#include "io/usage_error.h"

namespace py = pybind11;

namespace quadtune::python {

namespace {

// Options that choose how a tune runs, not what it evaluates: refused here.
constexpr const char* kRunOnly[] = {
    "out", "resume", "overwrite", "plot", "checkpoint-seconds", "test-interrupt-after"};

}  // namespace

TuneJob tune_job_from_arguments(const std::vector<std::string>& args, const char* takes) {
  try {
    const po::variables_map vm = read_tune_arguments(args);
    for (const char* option : kRunOnly) {
      if (vm.count(option) && !vm[option].defaulted()) {
        throw UsageError(fmt::format(
            "option '{}' chooses how a tune runs, not what it evaluates: {}", option, takes));
      }
    }
    return read_job(vm);
  } catch (const UsageError& e) {
    throw py::value_error(one_line(e.what()));
  }
}

SearchSpace search_space_of(const TuneJob& job) {
  try {
    return make_search_space(job);
  } catch (const UsageError& e) {
    throw py::value_error(one_line(e.what()));
  }
}

}  // namespace quadtune::python
