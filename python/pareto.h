// quadtune.Pareto: pareto's trade-off search as an object, through the library
// (pareto/gain_search.h run_gain_search, pareto/gain_front.h), no command line run and no files:
// built from pareto's options (the CLI's words, as every function of the package takes them)
// into the job `quadtune pareto` reads; run() searches with the GIL released and reports to a
// Python observer after the initial population and each generation, which may stop it. The search
// evaluates and keeps as its front what `quadtune pareto` with the same options writes to all.csv
// and front.csv, bit for bit, on any thread count (the reference sets, the validation, the files
// and the report are the command's, not the search's).
#pragma once

#include <pybind11/pybind11.h>

namespace quadtune::python {

// Adds the class _quadtune.Pareto to `m`.
void bind_pareto(pybind11::module_& m);

}  // namespace quadtune::python
