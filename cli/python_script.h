// The Python scripts compiled into the binary (scripts/plot_front.py, scripts/report.py), so that
// an installed quadtune needs no source tree, run with Debian's /usr/bin/python3, for which Debian
// installs matplotlib and numpy (scripts/setup.sh). Each script exits 0 when it wrote its file,
// 3 when a module it needs is missing (its one line of output names it), anything else on failure
// (its last line of output says why).
#pragma once

#include <string>
#include <vector>

namespace quadtune {

struct ScriptRun {
  int exit_code = -1;  // -1: it did not run to an exit (no shell, or killed).
  std::string output;  // Its stdout and stderr together, without the last '\n'.

  // When the script did not exit 0: "OUTPUT (apt-get install python3-matplotlib)" for a missing
  // module, else "PYTHON exited with CODE: LAST LINE".
  std::string failure() const;
};

// Debian's /usr/bin/python3 when it is there, else python3 from the PATH.
std::string python_interpreter();

// Writes `text` into `folder` as a temporary file named after `name` (and the pid), runs it with
// `args` (each quoted as one word), and removes the file and its log again.
ScriptRun run_embedded_script(const std::string& name, const char* text, const std::string& folder,
                              const std::vector<std::string>& args);

}  // namespace quadtune
