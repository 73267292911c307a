#include "cli/commands.h"

#include <unistd.h>

#include <fmt/format.h>

#include "cli/usage_error.h"
#include "core/nearest_name.h"

namespace quadtune {

bool CommandContext::shows_progress_line() const {
  return !progress && err == &std::cerr && ::isatty(STDERR_FILENO) != 0;
}

int run_command(const std::string& name, const CommandContext& context) {
  if (name == "simulate") return run_simulate(context);
  if (name == "tune") return run_tune(context);
  if (name == "pareto") return run_pareto(context);
  if (name == "optbench") return run_optbench(context);
  if (name == "sweep") return run_sweep(context);
  if (name == "bench") return run_bench(context);
  if (name == "export") return run_export(context);
  if (name == "identify") return run_identify(context);
  if (name == "report") return run_report(context);
  const std::string nearest = nearest_name(name, {"tune", "simulate", "optbench", "sweep", "bench",
                                                  "export", "pareto", "identify", "report"});
  throw UsageError(fmt::format(
      "unknown command '{}'{}; commands: tune, simulate, optbench, sweep, bench, export, pareto, "
      "identify, report",
      name, nearest.empty() ? "" : fmt::format(" (did you mean '{}'?)", nearest)));
}

}  // namespace quadtune
