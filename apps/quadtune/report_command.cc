// quadtune report DIR: writes DIR/report.html for the tune or pareto run in DIR (apps/quadtune/run_report.h).
#include <filesystem>

#include <fmt/format.h>
#include <fmt/ostream.h>

#include "apps/quadtune/commands.h"
#include "session/run_lock.h"
#include "apps/quadtune/run_report.h"
#include "io/usage_error.h"

namespace quadtune {

namespace {

const char* kHelp =
    "usage: quadtune report DIR\n\n"
    "Writes DIR/report.html for the tune or pareto run in DIR: one self-contained page with the\n"
    "run's gains (best_gains.ini, knee.ini) and the published set flown on its nominal scenario,\n"
    "the convergence, the gains, the validation tables or the front (failures in red) and the\n"
    "commands that re-fly them. tune and pareto write it at their end unless --plot false.\n"
    "Needs /usr/bin/python3 with matplotlib.\n";

}  // namespace

int report_command(const CommandContext& context) {
  const std::vector<std::string>& args = context.args;
  if (args.size() == 1 && (args[0] == "--help" || args[0] == "-h")) {
    *context.out << kHelp;
    return 0;
  }
  if (args.size() != 1 || args[0].empty() || args[0][0] == '-') {
    throw UsageError(fmt::format("takes one run folder, got {} argument{}: quadtune report DIR",
                                 args.size(), args.size() == 1 ? "" : "s"));
  }
  const std::string& dir = args[0];
  if (!std::filesystem::is_directory(dir)) {
    throw UsageError(fmt::format("{} is not a folder: quadtune report DIR", quote(dir)));
  }
  check_run_folder(dir);
  // A run still writing the folder refuses the report, which would read its files half-way.
  const RunLock lock(folder_lock_path(dir), dir, "report", *context.err);
  const std::size_t bytes = write_run_report(dir);
  fmt::print(*context.out, "wrote {}/report.html ({:.0f} kB)\n", dir, bytes / 1e3);
  return 0;
}

}  // namespace quadtune
