// quadtune.Tuner: tune's search as an object, through the library (tuner/tune.h), no command
// line run and no files: built from tune's options (the CLI's words, as every function of the
// package takes them) into the job `quadtune tune` reads; run() searches with the GIL released
// and reports to a Python observer between batches, which may stop it. The search asks for and
// finds what `quadtune tune` with the same options does, bit for bit, on any thread count (the
// validation flights, the files and the page are the command's, not the search's).
#pragma once

#include <pybind11/pybind11.h>

namespace quadtune::python {

// Adds the class _quadtune.Tuner to `m`.
void bind_tuner(pybind11::module_& m);

}  // namespace quadtune::python
