#include "apps/quadtune/commands.h"

#include <unistd.h>

#include <fmt/format.h>

#include "io/usage_error.h"
#include "core/nearest_name.h"

namespace quadtune {

bool CommandContext::shows_progress_line() const {
  return !progress && err == &std::cerr && ::isatty(STDERR_FILENO) != 0;
}

int run_command(const std::string& name, const CommandContext& context) {
  if (name == "simulate") return simulate_command(context);
  if (name == "tune") return tune_command(context);
  if (name == "pareto") return pareto_command(context);
  if (name == "optbench") return optbench_command(context);
  if (name == "sweep") return sweep_command(context);
  if (name == "bench") return bench_command(context);
  if (name == "export") return export_command(context);
  if (name == "identify") return identify_command(context);
  if (name == "report") return report_command(context);
  const std::string nearest = nearest_name(name, {"tune", "simulate", "optbench", "sweep", "bench",
                                                  "export", "pareto", "identify", "report"});
  throw UsageError(fmt::format(
      "unknown command '{}'{}; commands: tune, simulate, optbench, sweep, bench, export, pareto, "
      "identify, report",
      name, nearest.empty() ? "" : fmt::format(" (did you mean '{}'?)", nearest)));
}

}  // namespace quadtune
