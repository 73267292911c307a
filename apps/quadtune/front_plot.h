// front.png of a pareto run, drawn by scripts/plot_front.py (a copy of which is compiled into the
// binary, so an installed quadtune needs no source tree) with Debian's /usr/bin/python3 and its
// matplotlib. The picture is optional: a missing interpreter or matplotlib, or any failure of the
// script, is reported and never fails the run.
#pragma once

#include <string>

namespace quadtune {

struct FrontPlot {
  bool drawn = false;
  std::string note;  // Why not, when not drawn.
};

// Draws DIR/front.png from DIR's front.csv, all.csv and summary.json.
FrontPlot draw_front_plot(const std::string& dir);

// The script's text.
const char* front_plot_script();

}  // namespace quadtune
