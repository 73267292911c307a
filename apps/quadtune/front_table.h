// A pareto run's front.csv as `quadtune pareto --pick` reads it: by column name, every column the
// pick reads checked when it is read.
#pragma once

#include <string>
#include <vector>

#include "core/gains.h"

namespace quadtune {

struct FrontTable {
  std::vector<std::string> columns;
  std::vector<std::vector<double>> rows;      // Numeric columns (the rest NaN).
  std::vector<Gains> gains;                   // Each row's gain set, valid (validate()).
  int column(const std::string& name) const;  // -1 when absent.
};
// Throws std::runtime_error naming the file, and the line and column of a value: a column the
// pick preferring `prefer` (--prefer: knee, or an objective) reads that is missing (index, the
// metrics, the fitness, the gains and the law's own), a value there that is not a number, and one
// outside its range (an index that is not a whole number >= 0, a NaN or negative metric, a NaN
// fitness, a gain validate() refuses).
FrontTable read_front_table(const std::string& path, const std::string& prefer);

}  // namespace quadtune
