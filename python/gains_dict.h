// Gains as the package's dicts hold them, the form of simulate --json's "gains" object.
#pragma once

#include <pybind11/pybind11.h>

#include "core/gains.h"

namespace quadtune::python {

// The 14 gains, and for a law other than the seed's its name under "controller" and its own
// gains after them; then the structure's keys as a gains file names them, with gains_json's
// types (io/json.h).
pybind11::dict gains_dict(const Gains& gains);

}  // namespace quadtune::python
