// quadtune.fly: one flight through the library, no command line and no files: simulate's options
// (the CLI's words, as every function of the package takes them) read into the flight simulate
// reads, flown with the GIL released; what comes back is simulate --json's object
// (io/flight_json.h) and, on request, the trace as one array per column (sim/trace.h), the
// flight's doubles bit for bit.
#pragma once

#include <pybind11/pybind11.h>

namespace quadtune::python {

// Adds _quadtune.fly(args, trace) -> (JSON text, {column: float64 array} or None) to `m`.
void bind_fly(pybind11::module_& m);

}  // namespace quadtune::python
