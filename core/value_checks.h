// The one check most inputs of the simulator, the cost and the identification share, with the
// one message they all give.
#pragma once

#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

namespace quadtune {

// Throws std::invalid_argument "NAME = VALUE: must be finite and > 0" unless value is.
inline void require_positive(double value, const char* name) {
  if (!std::isfinite(value) || value <= 0.0) {
    throw std::invalid_argument(fmt::format("{} = {}: must be finite and > 0", name, value));
  }
}

}  // namespace quadtune
