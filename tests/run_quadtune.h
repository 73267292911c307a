// Runs the quadtune binary the tests were built beside (QUADTUNE_BINARY, a compile definition)
// through the shell, for the tests of the command line.
#pragma once

#include <sys/wait.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace quadtune::testing {

struct CommandResult {
  bool exited = false;  // False: killed by a signal (a crash or an abort).
  int exit_code = -1;   // -1 when killed.
  std::string out;      // What was captured, see Captured.
};

enum class Captured { kStdoutAndStderr, kStderrOnly };

// Runs `command` through sh -c; `out` is its stdout (redirect stderr into it as needed).
inline CommandResult run_shell(const std::string& command) {
  FILE* pipe = popen(command.c_str(), "r");
  if (pipe == nullptr) return {};
  std::string out;
  char buffer[4096];
  while (std::size_t n = std::fread(buffer, 1, sizeof buffer, pipe)) out.append(buffer, n);
  const int status = pclose(pipe);
  const bool exited = WIFEXITED(status);
  return {exited, exited ? WEXITSTATUS(status) : -1, out};
}

// `args` are shell words after the program name (quote them as the shell needs); `cwd`, when
// given, is the folder the command runs in.
inline CommandResult run_quadtune(const std::string& args,
                                  Captured captured = Captured::kStdoutAndStderr,
                                  const std::filesystem::path& cwd = {}) {
  const char* redirect = captured == Captured::kStderrOnly ? " 2>&1 >/dev/null" : " 2>&1";
  const std::string in = cwd.empty() ? "" : "cd '" + cwd.string() + "' && ";
  return run_shell(in + std::string(QUADTUNE_BINARY) + " " + args + redirect);
}

// The whole file as bytes ("" when it cannot be read).
inline std::string read_file_bytes(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

// `csv` (a history or all.csv: comment lines, a header row starting "index,", rows) with the
// field in `column` of the row of `index` set to `value`.
inline std::string with_field(const std::string& csv, long index, const std::string& column,
                              const std::string& value) {
  std::stringstream in(csv);
  std::string out;
  std::size_t at = 0;
  for (std::string line; std::getline(in, line);) {
    std::vector<std::string> fields;
    std::stringstream row(line);
    for (std::string field; std::getline(row, field, ',');) fields.push_back(field);
    if (line.rfind("index,", 0) == 0) {
      at = static_cast<std::size_t>(std::find(fields.begin(), fields.end(), column) -
                                    fields.begin());
    }
    if (line.rfind(std::to_string(index) + ",", 0) == 0) {
      fields.at(at) = value;
      line.clear();
      for (const std::string& field : fields) line += (line.empty() ? "" : ",") + field;
    }
    out += line + "\n";
  }
  return out;
}

}  // namespace quadtune::testing
