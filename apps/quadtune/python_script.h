// The Python scripts compiled into the binary (scripts/plot_front.py, scripts/report.py,
// scripts/identify_report.py and the page module they share, scripts/report_page.py), so that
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

// A temporary folder (under the system's, TMPDIR), removed with its contents when it goes.
// Throws std::runtime_error when it cannot be made.
class ScratchFolder {
 public:
  ScratchFolder();
  ~ScratchFolder();
  ScratchFolder(const ScratchFolder&) = delete;
  ScratchFolder& operator=(const ScratchFolder&) = delete;
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

// Debian's /usr/bin/python3 when it is there, else python3 from the PATH.
std::string python_interpreter();

// A script's file name and text (one compiled in).
struct EmbeddedScript {
  std::string name;
  const char* text;
};

// Writes `script`, and each of `modules` for it to import, under their names into a temporary
// folder of their own inside `folder`, runs the script with `args` (each quoted as one word),
// and removes that folder again. Throws std::runtime_error when the folder cannot be made.
ScriptRun run_embedded_script(const EmbeddedScript& script, const std::string& folder,
                              const std::vector<std::string>& args,
                              const std::vector<EmbeddedScript>& modules = {});

}  // namespace quadtune
