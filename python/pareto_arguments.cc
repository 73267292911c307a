#include "python/pareto_arguments.h"

#include <fmt/format.h>
#include <pybind11/pybind11.h>

#include "io/usage_error.h"

namespace py = pybind11;

namespace quadtune::python {

namespace {

// Options that choose how a pareto run is kept on disk or what its report flies beside the
// front, not what its search finds: refused, each with why.
constexpr const char* kRunOnly = "chooses how a pareto run runs, not what it finds";
constexpr const char* kReportOnly =
    "names gain sets the command's report flies beside the front, not what the search finds";
struct Refused {
  const char* option;
  const char* why;
};
constexpr Refused kRefused[] = {{"out", kRunOnly},
                                {"resume", kRunOnly},
                                {"overwrite", kRunOnly},
                                {"plot", kRunOnly},
                                {"checkpoint-seconds", kRunOnly},
                                {"test-interrupt-after", kRunOnly},
                                {"mark", kReportOnly}};

}  // namespace

ParetoJob pareto_job_from_arguments(const std::vector<std::string>& args, const char* takes) {
  try {
    const po::variables_map vm = read_pareto_arguments(args);
    for (const Refused& r : kRefused) {
      if (vm.count(r.option) && !vm[r.option].defaulted()) {
        throw UsageError(fmt::format("option '{}' {}: {}", r.option, r.why, takes));
      }
    }
    return read_pareto_job(vm);
  } catch (const UsageError& e) {
    throw py::value_error(one_line(e.what()));
  }
}

}  // namespace quadtune::python
