#include "cli/python_script.h"

#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>

#include <fmt/format.h>

#include "cli/usage_error.h"
#include "core/atomic_file.h"

namespace quadtune {

std::string ScriptRun::failure() const {
  if (exit_code == 3) return fmt::format("{} (apt-get install python3-matplotlib)", output);
  const auto last = output.rfind('\n');
  return fmt::format("{} exited with {}: {}", python_interpreter(), exit_code,
                     last == std::string::npos ? output : output.substr(last + 1));
}

std::string python_interpreter() {
  return std::filesystem::exists("/usr/bin/python3") ? "/usr/bin/python3" : "python3";
}

ScriptRun run_embedded_script(const std::string& name, const char* text, const std::string& folder,
                              const std::vector<std::string>& args) {
  const std::string script = fmt::format("{}/.{}.tmp-{}", folder, name, ::getpid());
  const std::string log = fmt::format("{}/.{}.log.tmp-{}", folder, name, ::getpid());
  write_file_atomically(script, text);
  std::string command = fmt::format("{} -B {}", python_interpreter(), shell_quote(script));
  for (const std::string& arg : args) command.append(" ").append(shell_quote(arg));
  const int status = std::system(fmt::format("{} >{} 2>&1", command, shell_quote(log)).c_str());
  ScriptRun run;
  std::ifstream in(log);
  run.output.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  while (!run.output.empty() && run.output.back() == '\n') run.output.pop_back();
  std::error_code ec;
  std::filesystem::remove(script, ec);
  std::filesystem::remove(log, ec);
  run.exit_code = status != -1 && WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return run;
}

}  // namespace quadtune
