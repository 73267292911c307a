#include "apps/quadtune/python_script.h"

#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <stdexcept>

#include <fmt/format.h>
#include <stdlib.h>

#include "io/usage_error.h"
#include "core/atomic_file.h"

namespace quadtune {

std::string ScriptRun::failure() const {
  if (exit_code == 3) return fmt::format("{} (apt-get install python3-matplotlib)", output);
  const auto last = output.rfind('\n');
  return fmt::format("{} exited with {}: {}", python_interpreter(), exit_code,
                     last == std::string::npos ? output : output.substr(last + 1));
}

ScratchFolder::ScratchFolder() {
  std::string pattern =
      (std::filesystem::temp_directory_path() / "quadtune-report-XXXXXX").string();
  if (::mkdtemp(pattern.data()) == nullptr) {
    throw std::runtime_error(fmt::format("cannot create a temporary folder {}", pattern));
  }
  path_ = pattern;
}

ScratchFolder::~ScratchFolder() {
  std::error_code ec;
  std::filesystem::remove_all(path_, ec);
}

std::string python_interpreter() {
  return std::filesystem::exists("/usr/bin/python3") ? "/usr/bin/python3" : "python3";
}

ScriptRun run_embedded_script(const EmbeddedScript& script, const std::string& folder,
                              const std::vector<std::string>& args,
                              const std::vector<EmbeddedScript>& modules) {
  namespace fs = std::filesystem;
  std::string own = fmt::format("{}/.quadtune-script-XXXXXX", folder);
  if (::mkdtemp(own.data()) == nullptr) {
    throw std::runtime_error(fmt::format("cannot create a temporary folder {}", own));
  }
  const std::string path = own + "/" + script.name, log = own + "/output.log";
  write_file_atomically(path, script.text);
  for (const EmbeddedScript& module : modules) {
    write_file_atomically(own + "/" + module.name, module.text);
  }
  std::string command = fmt::format("{} -B {}", python_interpreter(), shell_quote(path));
  for (const std::string& arg : args) command.append(" ").append(shell_quote(arg));
  const int status = std::system(fmt::format("{} >{} 2>&1", command, shell_quote(log)).c_str());
  ScriptRun run;
  {
    std::ifstream in(log);
    run.output.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  }
  while (!run.output.empty() && run.output.back() == '\n') run.output.pop_back();
  std::error_code ec;
  fs::remove_all(own, ec);
  run.exit_code = status != -1 && WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return run;
}

}  // namespace quadtune
