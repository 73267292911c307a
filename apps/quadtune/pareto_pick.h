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

#include "apps/quadtune/commands.h"
#include "apps/quadtune/front_table.h"
#include "io/option_parsing.h"

namespace quadtune {

po::options_description pareto_pick_options();

struct PickRules {
  double max_rms_m = -1.0;  // < 0: no bound.
  double max_saturation = -1.0;
  double max_chattering_rad_s2 = -1.0;
  std::string prefer = "knee";
};

// The row the rules choose, or -1 when no row is within the bounds.
int pick_row(const FrontTable& front, const PickRules& rules);

int pareto_pick_command(const CommandContext& context);

}  // namespace quadtune
