#include "cli/run_report.h"

#include <filesystem>
#include <sstream>
#include <stdexcept>
#include <utility>
#include <vector>

#include <fmt/format.h>
#include <stdlib.h>

#include "cli/commands.h"
#include "cli/python_script.h"
#include "cli/run_folder.h"
#include "cli/usage_error.h"
#include "core/atomic_file.h"

namespace quadtune {

namespace {

namespace fs = std::filesystem;

// The files a tune writes that the page is built from (validation.csv too, once it was flown).
const std::vector<std::string> kTuneFiles = {"summary.json", "history.csv", "best_gains.ini",
                                             "scenario.ini", "config.ini"};

// A temporary folder, removed with its contents when it goes.
class ScratchFolder {
 public:
  ScratchFolder() {
    std::string pattern = (fs::temp_directory_path() / "quadtune-report-XXXXXX").string();
    if (::mkdtemp(pattern.data()) == nullptr) {
      throw std::runtime_error(fmt::format("cannot create a temporary folder {}", pattern));
    }
    path_ = pattern;
  }
  ~ScratchFolder() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  ScratchFolder(const ScratchFolder&) = delete;
  ScratchFolder& operator=(const ScratchFolder&) = delete;
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

// `quadtune simulate` with `args`, its table kept from the terminal; throws naming `what`.
void fly(const std::vector<std::string>& args, const std::string& what) {
  std::ostringstream out, err;
  CommandContext context;
  context.args = args;
  context.command_line = "quadtune simulate";
  context.out = &out;
  context.err = &err;
  try {
    if (run_simulate(context) == 0) return;
  } catch (const std::exception& e) {
    throw std::runtime_error(fmt::format("flying {} failed: {}", what, e.what()));
  }
  throw std::runtime_error(fmt::format("flying {} failed: {}", what, one_line(err.str())));
}

}  // namespace

void check_tune_folder(const std::string& dir) {
  if (fs::exists(fs::path(dir) / "front.csv")) {
    throw UsageError(
        fmt::format("{} holds a pareto run: report builds the page of a tune folder", quote(dir)));
  }
  for (const std::string& file : kTuneFiles) {
    if (!fs::exists(fs::path(dir) / file)) {
      throw UsageError(fmt::format(
          "{} holds no tune run: {} is missing (a tune folder has {})", quote(dir), file,
          "summary.json, history.csv, best_gains.ini, scenario.ini and config.ini"));
    }
  }
}

std::size_t write_run_report(const std::string& dir) {
  check_tune_folder(dir);
  const std::string at = fs::absolute(dir).lexically_normal().string();
  const std::string scenario = at + "/scenario.ini";
  const ScratchFolder scratch;
  const std::string tuned = scratch.path() + "/tuned.csv";
  const std::string published = scratch.path() + "/published.csv";
  fly({"--config", scenario, "--gains", at + "/best_gains.ini", "--trace", tuned}, "the tuned set");
  fly({"--config", scenario, "--trace", published}, "the published set");

  // The page's re-fly commands, each a label and a command that runs from anywhere.
  const std::string here = "cd " + shell_quote(at) + " && ";
  std::vector<std::pair<std::string, std::string>> commands = {
      {"The tuned set on the nominal scenario",
       here + "quadtune simulate --config scenario.ini --gains best_gains.ini"},
      {"The published set on it", here + "quadtune simulate --config scenario.ini"}};
  if (fs::exists(at + "/validation.ini")) {
    commands.push_back({"The validation (validation.csv)",
                        here + "quadtune sweep --config validation.ini --out check.csv"});
  }
  commands.push_back({"The tune again, into a new folder",
                      "quadtune tune --config " + shell_quote(at + "/config.ini") + " --out " +
                          shell_quote(at + "-again")});
  commands.push_back({"This page", "quadtune report " + shell_quote(at)});

  const std::string page = scratch.path() + "/report.html";
  std::vector<std::string> args = {at, "--tuned", tuned, "--published", published, "--out", page};
  for (const auto& [label, command] : commands) {
    args.insert(args.end(), {"--command", label + "=" + command});
  }
  const ScriptRun run = run_embedded_script("report.py", report_script(), scratch.path(), args);
  if (run.exit_code != 0) {
    throw std::runtime_error(run.failure());
  }
  const std::string html = read_text(page);
  if (html.empty()) {
    throw std::runtime_error(fmt::format("{} wrote no page", python_interpreter()));
  }
  write_file_atomically(at + "/report.html", html);
  return html.size();
}

}  // namespace quadtune
