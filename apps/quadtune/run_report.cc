#include "apps/quadtune/run_report.h"

#include <filesystem>
#include <sstream>
#include <stdexcept>
#include <utility>
#include <vector>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "apps/quadtune/commands.h"
#include "apps/quadtune/python_script.h"
#include "session/run_folder.h"
#include "io/usage_error.h"
#include "core/atomic_file.h"

namespace quadtune {

namespace {

namespace fs = std::filesystem;

// What the page is built from in each kind of run folder (a tune's validation.csv and a pareto
// run's front.png too, when there).
struct RunFiles {
  const char* command;
  std::vector<std::string> files;  // front.csv marks a pareto folder.
  const char* gains;               // The set flown against the published one.
};
const RunFiles kTuneRun = {
    "tune",
    {"history.csv", "summary.json", "best_gains.ini", "scenario.ini", "config.ini"},
    "best_gains.ini"};
const RunFiles kParetoRun = {
    "pareto",
    {"front.csv", "all.csv", "summary.json", "knee.ini", "scenario.ini", "config.ini"},
    "knee.ini"};

// `quadtune simulate` with `args`, its table kept from the terminal; throws naming `what`.
void fly(const std::vector<std::string>& args, const std::string& what) {
  std::ostringstream out, err;
  CommandContext context;
  context.args = args;
  context.command_line = "quadtune simulate";
  context.out = &out;
  context.err = &err;
  try {
    if (simulate_command(context) == 0) return;
  } catch (const std::exception& e) {
    throw std::runtime_error(fmt::format("flying {} failed: {}", what, e.what()));
  }
  throw std::runtime_error(fmt::format("flying {} failed: {}", what, one_line(err.str())));
}

const RunFiles& run_files(const std::string& dir) {
  const RunFiles& run = fs::exists(fs::path(dir) / "front.csv") ? kParetoRun : kTuneRun;
  for (const std::string& file : run.files) {
    if (!fs::exists(fs::path(dir) / file)) {
      throw UsageError(
          fmt::format("{} holds no tune or pareto run: {} is missing (a {} folder has {})",
                      quote(dir), file, run.command, fmt::join(run.files, ", ")));
    }
  }
  return run;
}

// The options after "--gains published" on scenario.ini's line that flies the published set as
// the run flew it (the seed's law and structure, gain_options.h's published_set_arguments); none
// when there is no such line (a run on the seed's design).
std::vector<std::string> published_set_options_in(const std::string& scenario_text) {
  std::istringstream text(scenario_text);
  for (std::string line; std::getline(text, line);) {
    const std::string gains = "--gains published";
    const std::size_t at = line.find(gains);
    if (line.rfind("# the ", 0) != 0 ||
        line.find(" published set: quadtune simulate ") == std::string::npos ||
        at == std::string::npos) {
      continue;
    }
    std::istringstream words(line.substr(at + gains.size()));
    std::vector<std::string> out;
    for (std::string word; words >> word;) out.push_back(word);
    return out;
  }
  return {};
}

}  // namespace

void check_run_folder(const std::string& dir) { run_files(dir); }

std::size_t write_run_report(const std::string& dir) {
  const RunFiles& run = run_files(dir);
  const std::string at = fs::absolute(dir).lexically_normal().string();
  const std::string scenario = at + "/scenario.ini";
  const ScratchFolder scratch;
  const std::string tuned = scratch.path() + "/tuned.csv";
  const std::string gains = run.gains;
  const std::string published = scratch.path() + "/published.csv";
  fly({"--config", scenario, "--gains", at + "/" + gains, "--trace", tuned}, gains);
  std::vector<std::string> published_args = {"--config", scenario, "--trace", published};
  const std::vector<std::string> as_flown = published_set_options_in(read_text(scenario));
  published_args.insert(published_args.end(), as_flown.begin(), as_flown.end());
  fly(published_args, "the published set");

  // The page's re-fly commands, each a label and a command that runs from anywhere.
  const std::string here = "cd " + shell_quote(at) + " && ";
  std::vector<std::pair<std::string, std::string>> commands = {
      {fmt::format("{} on the nominal scenario", gains),
       here + "quadtune simulate --config scenario.ini --gains " + gains},
      {fmt::format("The published set on it, as the {} flew it", run.command),
       here + "quadtune simulate --config scenario.ini" +
           (as_flown.empty() ? "" : fmt::format(" {}", fmt::join(as_flown, " ")))}};
  if (fs::exists(at + "/validation.ini")) {
    commands.push_back({"The validation (validation.csv)",
                        here + "quadtune sweep --config validation.ini --out check.csv"});
  }
  if (&run == &kParetoRun) {
    commands.push_back({"A point of the front as a gains file (--prefer knee|OBJECTIVE)",
                        "quadtune pareto --pick " + shell_quote(at) + " --out picked.ini"});
  }
  commands.push_back({fmt::format("The {} again, into a new folder", run.command),
                      fmt::format("quadtune {} --config {} --out {}", run.command,
                                  shell_quote(at + "/config.ini"), shell_quote(at + "-again"))});
  commands.push_back({"This page", "quadtune report " + shell_quote(at)});

  const std::string page = scratch.path() + "/report.html";
  std::vector<std::string> args = {at, "--tuned", tuned, "--published", published, "--out", page};
  for (const auto& [label, command] : commands) {
    args.insert(args.end(), {"--command", label + "=" + command});
  }
  const ScriptRun script = run_embedded_script({"report.py", report_script()}, scratch.path(), args,
                                               {{"report_page.py", report_page_script()}});
  if (script.exit_code != 0) throw std::runtime_error(script.failure());
  const std::string html = read_text(page);
  if (html.empty()) {
    throw std::runtime_error(fmt::format("{} wrote no page", python_interpreter()));
  }
  write_file_atomically(at + "/report.html", html);
  return html.size();
}

}  // namespace quadtune
