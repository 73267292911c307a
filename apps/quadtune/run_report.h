// report.html of a tune or pareto folder: one self-contained page (figures inline, no network)
// that a person opens in a browser. It shows the run's set (a tune's best gains, a front's knee)
// and the published set flown on the run's nominal scenario (x-y path, position error against
// time, rotor commands), the convergence of the search, the gains, the commands that re-fly each
// of them, and for a tune the held-out validation and the out-of-distribution cases, for a pareto
// run its front.png and the front's points with their validation, failures in red.
//
// The two flights are flown again here, exactly as the page's commands fly them
// (`quadtune simulate --config scenario.ini [--gains best_gains.ini|knee.ini]` in the folder), and
// drawn with scripts/report.py (apps/quadtune/python_script.h), which builds the page with matplotlib.
#pragma once

#include <cstddef>
#include <string>

namespace quadtune {

// The script's text, and that of the page module it imports (scripts/report_page.py).
const char* report_script();
const char* report_page_script();

// Throws UsageError unless DIR holds a tune run's files or a pareto run's (one with front.csv),
// naming the first that is missing.
void check_run_folder(const std::string& dir);

// Writes DIR/report.html (atomically) for the run in DIR and returns its size in bytes.
// Throws as check_run_folder does, and std::runtime_error when the page cannot be built
// (matplotlib missing, a flight or the script failed), naming the cause. Takes no lock: the
// caller holds DIR's (tune, or `quadtune report`).
std::size_t write_run_report(const std::string& dir);

}  // namespace quadtune
