// quadtune.Problem: tune's training problem for an optimiser written in Python (Optuna, pycma,
// Nevergrad, one's own). Built from tune's options (the CLI's words, as every function of the
// package takes them) into the job `quadtune tune` reads, with its training scenarios, its cost
// and, under --tracking-scales reference, the tracking scales tune takes from the start gains'
// flights; evaluate() flies rows of gains through the library's Evaluator, the one tune's search
// calls, so a row costs what tune's history records for the same gains, bit for bit, on any
// thread count.
#pragma once

#include <pybind11/pybind11.h>

namespace quadtune::python {

// Adds the class _quadtune.Problem to `m`.
void bind_problem(pybind11::module_& m);

}  // namespace quadtune::python
