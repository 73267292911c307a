#include "apps/quadtune/front_plot.h"

#include <fmt/format.h>

#include "apps/quadtune/python_script.h"

namespace quadtune {

FrontPlot draw_front_plot(const std::string& dir) {
  FrontPlot plot;
  ScriptRun run;
  try {
    run = run_embedded_script({"plot_front.py", front_plot_script()}, dir, {dir});
  } catch (const std::exception& e) {
    plot.note = fmt::format("not drawn ({})", e.what());
    return plot;
  }
  plot.drawn = run.exit_code == 0;
  if (!plot.drawn) {
    plot.note = run.exit_code == 3 ? "skipped, " + run.failure()
                                   : fmt::format("not drawn ({})", run.failure());
  }
  return plot;
}

}  // namespace quadtune
