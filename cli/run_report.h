// report.html of a tune folder: one self-contained page (figures inline, no network) that a person
// opens in a browser. It shows the tuned and the published set flown on the tune's nominal
// scenario (x-y path, position error against time, rotor commands), the convergence of the
// search, the gains, the held-out validation and the out-of-distribution cases with the failed
// flights in red, and the commands that re-fly each of them.
//
// The two flights are flown again here, exactly as the page's commands fly them
// (`quadtune simulate --config scenario.ini [--gains best_gains.ini]` in the folder), and drawn
// with scripts/report.py (cli/python_script.h), which builds the page with matplotlib.
#pragma once

#include <cstddef>
#include <string>

namespace quadtune {

// The script's text.
const char* report_script();

// Throws UsageError unless DIR holds a tune run's files, naming the first that is missing (or
// that DIR holds a pareto run).
void check_tune_folder(const std::string& dir);

// Writes DIR/report.html (atomically) for the tune run in DIR and returns its size in bytes.
// Throws as check_tune_folder does, and std::runtime_error when the page cannot be built
// (matplotlib missing, a flight or the script failed), naming the cause. Takes no lock: the
// caller holds DIR's (tune, or `quadtune report`).
std::size_t write_run_report(const std::string& dir);

}  // namespace quadtune
