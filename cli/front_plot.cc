#include "cli/front_plot.h"

#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>

#include <fmt/format.h>

#include "cli/usage_error.h"
#include "core/atomic_file.h"

namespace quadtune {

namespace {

std::string python() {
  // Debian's interpreter first: Debian installs matplotlib for it (docs/python.md).
  return std::filesystem::exists("/usr/bin/python3") ? "/usr/bin/python3" : "python3";
}

}  // namespace

FrontPlot draw_front_plot(const std::string& dir) {
  FrontPlot plot;
  const std::string script = fmt::format("{}/.plot_front.py.tmp-{}", dir, ::getpid());
  const std::string log = fmt::format("{}/.plot_front.log.tmp-{}", dir, ::getpid());
  try {
    write_file_atomically(script, front_plot_script());
  } catch (const std::exception& e) {
    plot.note = fmt::format("not drawn ({})", e.what());
    return plot;
  }
  const int status = std::system(fmt::format("{} -B {} {} >{} 2>&1", python(), shell_quote(script),
                                             shell_quote(dir), shell_quote(log))
                                     .c_str());
  std::ifstream in(log);
  std::string output((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  while (!output.empty() && output.back() == '\n') output.pop_back();
  std::error_code ec;
  std::filesystem::remove(script, ec);
  std::filesystem::remove(log, ec);
  const int code = status != -1 && WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  if (code == 0) {
    plot.drawn = true;
  } else if (code == 3) {
    plot.note = fmt::format("skipped, {} (apt-get install python3-matplotlib)", output);
  } else {
    const auto last = output.rfind('\n');
    plot.note = fmt::format("not drawn ({} exited with {}: {})", python(), code,
                            last == std::string::npos ? output : output.substr(last + 1));
  }
  return plot;
}

}  // namespace quadtune
