// `quadtune pareto --pick DIR`: a point of a front chosen by rules and written as a gains file.
//
// The rules: the bounds --max-rms (m), --max-saturation (share) and --max-chattering (rad/s^2) on
// front.csv's columns (the training plants' metrics) keep the points within every bound given;
// among them --prefer chooses: `knee` (the default: nearest the ideal point of the points kept,
// each objective's fitness scaled to [0, 1] over them, pareto/front.h) or an objective (the lowest
// physical value of its column; ties to the lowest index).
#pragma once

#include <string>
#include <vector>

#include "cli/commands.h"
#include "cli/option_parsing.h"
#include "core/gains.h"

namespace quadtune {

po::options_description pareto_pick_options();

struct PickRules {
  double max_rms_m = -1.0;  // < 0: no bound.
  double max_saturation = -1.0;
  double max_chattering_rad_s2 = -1.0;
  std::string prefer = "knee";
};

// A front.csv read by column name, every column the pick reads checked when it is read.
struct FrontTable {
  std::vector<std::string> columns;
  std::vector<std::vector<double>> rows;      // Numeric columns (the rest NaN).
  std::vector<Gains> gains;                   // Each row's gain set, valid (validate()).
  int column(const std::string& name) const;  // -1 when absent.
};
// Throws std::runtime_error naming the file, and the line and column of a value: a column the
// pick with `rules` reads that is missing (index, the metrics, the fitness, the gains and the
// law's own), a value there that is not a number, and one outside its range (an index that is not
// a whole number >= 0, a NaN or negative metric, a NaN fitness, a gain validate() refuses).
FrontTable read_front_table(const std::string& path, const PickRules& rules);

// The row the rules choose, or -1 when no row is within the bounds.
int pick_row(const FrontTable& front, const PickRules& rules);

int pareto_pick_command(const CommandContext& context);

}  // namespace quadtune
