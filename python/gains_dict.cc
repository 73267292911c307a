#include "python/gains_dict.h"

#include <string>

#include "io/json.h"
#include "io/structure_options.h"

namespace py = pybind11;

namespace quadtune::python {

py::dict gains_dict(const Gains& gains) {
  py::dict d;
  if (gains.controller != ControllerKind::kSeed) {
    d["controller"] = py::str(std::string(to_string(gains.controller)));
  }
  const auto names = gain_names(gains.controller);
  const auto values = gain_values(gains);
  for (std::size_t i = 0; i < names.size(); ++i) d[py::str(std::string(names[i]))] = values[i];
  // The structure as gains_json writes it (io/json.h): the same keys, the same types.
  const py::dict parsed =
      py::module_::import("json").attr("loads")(gains_json(gains)).cast<py::dict>();
  for (const auto& [key, text] : structure_keys(gains.structure))
    d[py::str(key)] = parsed[py::str(key)];
  return d;
}

}  // namespace quadtune::python
