// Interrupting `quadtune tune` and resuming it: SIGINT or SIGTERM stops a run with every file
// complete and exit 130 or 143; `tune --resume DIR` then ends with the files of the uninterrupted
// run, byte for byte (summary.json but for wall_time_s and threads), for CMA-ES, an NLopt
// algorithm and a polished run, from any point: after a known evaluation (the hidden
// --test-interrupt-after sends the process SIGINT itself), at a moment the test does not choose,
// in the last batch, before anything was evaluated, from a history shorter than its summary.
#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "tests/run_quadtune.h"

namespace {

namespace fs = std::filesystem;

std::string shell_quote(const std::string& s) { return "'" + s + "'"; }

using quadtune::testing::CommandResult;

// stderr alone: what a run prints on stdout is not under test here. Every tune runs with
// --plot false: report.html is tests/report_check.sh's, and the folders compared here are the
// run's data.
CommandResult quadtune(const std::string& args) {
  const bool tune = args.rfind("tune ", 0) == 0;
  return quadtune::testing::run_quadtune(args + (tune ? " --plot false" : ""),
                                         quadtune::testing::Captured::kStderrOnly);
}

std::string read(const fs::path& path) { return quadtune::testing::read_file_bytes(path); }

long history_rows(const fs::path& dir) {
  std::ifstream in(dir / "history.csv");
  long rows = -1;  // The header row.
  for (std::string line; std::getline(in, line);) rows += !line.empty() && line[0] != '#';
  return rows;
}

// summary.json without the fields that depend on the machine rather than the run.
std::string comparable_summary(const fs::path& dir) {
  std::stringstream in(read(dir / "summary.json"));
  std::string out;
  for (std::string line; std::getline(in, line);) {
    if (line.find("\"wall_time_s\"") != std::string::npos) continue;
    if (line.find("\"threads\"") != std::string::npos) continue;
    out += line + "\n";
  }
  return out;
}

const std::vector<std::string> kRunFiles = {"history.csv",  "best_gains.ini", "config.ini",
                                            "scenario.ini", "validation.csv", "validation.ini",
                                            "summary.json"};

void expect_same_run(const fs::path& expected, const fs::path& actual) {
  for (const std::string& name : kRunFiles) {
    if (name == "summary.json") continue;
    const std::string a = read(expected / name), b = read(actual / name);
    EXPECT_FALSE(a.empty()) << name;
    EXPECT_TRUE(a == b) << name << " differs between " << expected << " and " << actual;
  }
  EXPECT_EQ(comparable_summary(expected), comparable_summary(actual));
  // Nothing else is left behind (no temporary files of a killed run).
  for (const auto& entry : fs::directory_iterator(actual)) {
    const std::string name = entry.path().filename().string();
    EXPECT_TRUE(std::find(kRunFiles.begin(), kRunFiles.end(), name) != kRunFiles.end())
        << "left behind: " << name;
  }
}

class Resume : public ::testing::Test {
 protected:
  static fs::path folder(const std::string& name) {
    const fs::path dir = fs::temp_directory_path() / "quadtune_resume_test" / name;
    fs::remove_all(dir);
    fs::create_directories(dir.parent_path());
    return dir;
  }
  // A 3 s flight on the design plant, on one training plant unless the options say otherwise:
  // fast, and still a search worth resuming.
  static std::string tune(const std::string& options, const fs::path& out) {
    const bool plants = options.find("--scenarios") != std::string::npos;
    return "tune --plant design --hold 2 --waypoints '0,0,0,0; 1,0,0,0.3' --seed 11 " +
           std::string(plants ? "" : "--scenarios 1 ") + "--validation-plants 2 " + options +
           " --out " + shell_quote(out.string());
  }
  // Runs uninterrupted into `reference`, interrupted after `after` evaluations into `run`, and
  // resumes `run`.
  static void interrupt_and_resume(const std::string& options, long after,
                                   const std::string& name) {
    const fs::path reference = folder(name + "_reference"), run = folder(name);
    ASSERT_EQ(quadtune(tune(options, reference)).exit_code, 0);
    const CommandResult stopped =
        quadtune(tune(options, run) + " --checkpoint-seconds 0 --test-interrupt-after " +
                 std::to_string(after));
    ASSERT_EQ(stopped.exit_code, 130) << stopped.out;
    EXPECT_NE(stopped.out.find("stopped by SIGINT"), std::string::npos) << stopped.out;
    EXPECT_NE(stopped.out.find("--resume"), std::string::npos) << stopped.out;
    const std::string summary = read(run / "summary.json");
    EXPECT_NE(summary.find("\"status\": \"interrupted\""), std::string::npos) << summary;
    EXPECT_NE(summary.find("\"signal\": \"SIGINT\""), std::string::npos) << summary;
    EXPECT_GE(history_rows(run), after);  // The batch in flight was finished and written.
    EXPECT_LT(history_rows(run), history_rows(reference));
    // Checkpointed in whole rows: a prefix of the uninterrupted run's history.
    const std::string partial = read(run / "history.csv");
    EXPECT_EQ(read(reference / "history.csv").rfind(partial, 0), 0u);
    EXPECT_EQ(partial.back(), '\n');
    const CommandResult resumed = quadtune("tune --resume " + shell_quote(run.string()));
    ASSERT_EQ(resumed.exit_code, 0) << resumed.out;
    expect_same_run(reference, run);
  }
};

TEST_F(Resume, CmaesResumesToTheFilesOfTheUninterruptedRun) {
  interrupt_and_resume("--budget 300", 40, "cmaes");
}

TEST_F(Resume, BobyqaResumesToTheFilesOfTheUninterruptedRun) {
  // NLopt's state cannot be saved: the replay is what makes this exact.
  interrupt_and_resume("--algo bobyqa --budget 120", 30, "bobyqa");
}

TEST_F(Resume, APolishInterruptedHalfwayResumes) {
  // 70 search evaluations, then the polish: stopped inside it.
  interrupt_and_resume("--budget 100 --refine none --polish --polish-share 0.3 --free kp,kd,k1", 73,
                       "polish");
}

TEST_F(Resume, ARefinementInterruptedHalfwayResumes) {
  // 80 search evaluations, then 20 of Sbplx: stopped inside them.
  interrupt_and_resume("--budget 100 --free kp,kd,k1", 85, "refine");
}

TEST_F(Resume, PerCandidateNoiseOnSeveralScenariosResumes) {
  interrupt_and_resume("--algo random --budget 120 --scenarios 3 --noise-streams per-candidate", 20,
                       "random_scenarios");
}

TEST_F(Resume, ASignalInTheLastBatchStillEndsComplete) {
  const fs::path reference = folder("last_reference"), run = folder("last");
  const std::string options = "--budget 60";
  ASSERT_EQ(quadtune(tune(options, reference)).exit_code, 0);
  const CommandResult r = quadtune(tune(options, run) + " --test-interrupt-after 60");
  EXPECT_EQ(r.exit_code, 130) << r.out;
  EXPECT_NE(read(run / "summary.json").find("\"status\": \"complete\""), std::string::npos);
  const CommandResult again = quadtune("tune --resume " + shell_quote(run.string()));
  EXPECT_EQ(again.exit_code, 0) << again.out;
  EXPECT_NE(again.out.find("nothing to resume"), std::string::npos) << again.out;
  expect_same_run(reference, run);
}

TEST_F(Resume, ResumingTwiceAndOnOtherThreadCountsGivesTheSameFiles) {
  const fs::path reference = folder("twice_reference"), run = folder("twice");
  const std::string options = "--budget 200 --algo sbplx";
  ASSERT_EQ(quadtune(tune(options, reference)).exit_code, 0);
  ASSERT_EQ(quadtune(tune(options, run) + " --test-interrupt-after 30").exit_code, 130);
  // Interrupted again while resuming, on one thread.
  ASSERT_EQ(quadtune("tune --resume " + shell_quote(run.string()) +
                     " --threads 1 --test-interrupt-after 90 --checkpoint-seconds 0")
                .exit_code,
            130);
  EXPECT_GE(history_rows(run), 90);
  ASSERT_EQ(quadtune("tune --resume " + shell_quote(run.string()) + " --threads 2").exit_code, 0);
  expect_same_run(reference, run);
}

TEST_F(Resume, FromAFolderThatHoldsOnlyItsConfig) {
  // What a run killed right after writing config.ini leaves: resume runs it all.
  const fs::path reference = folder("config_only_reference"), run = folder("config_only");
  const std::string options = "--budget 80";
  ASSERT_EQ(quadtune(tune(options, reference)).exit_code, 0);
  fs::create_directories(run);
  fs::copy_file(reference / "config.ini", run / "config.ini");
  std::ofstream(run / "history.csv.tmp-99999") << "torn";  // A killed run's temporary file.
  const CommandResult r = quadtune("tune --resume " + shell_quote(run.string()));
  ASSERT_EQ(r.exit_code, 0) << r.out;
  expect_same_run(reference, run);
}

// A checkpoint appends the rows since the last one to the history on disk instead of writing the
// whole file again: the file resumed is the file the interrupted run wrote, grown.
TEST_F(Resume, AResumedRunAppendsToItsHistoryInPlace) {
  const fs::path reference = folder("append_reference"), run = folder("append");
  const std::string options = "--budget 150";
  ASSERT_EQ(quadtune(tune(options, reference)).exit_code, 0);
  ASSERT_EQ(
      quadtune(tune(options, run) + " --checkpoint-seconds 0 --test-interrupt-after 40").exit_code,
      130);
  struct stat before {};
  ASSERT_EQ(stat((run / "history.csv").c_str(), &before), 0);
  const CommandResult r =
      quadtune("tune --resume " + shell_quote(run.string()) + " --checkpoint-seconds 0");
  ASSERT_EQ(r.exit_code, 0) << r.out;
  struct stat after {};
  ASSERT_EQ(stat((run / "history.csv").c_str(), &after), 0);
  EXPECT_EQ(after.st_ino, before.st_ino) << "history.csv was written anew, not appended to";
  expect_same_run(reference, run);
}

// What a crash in the middle of an append leaves after the last complete row: part of the next
// row, or zeros where a file system extended the file before it wrote the data. Resume cuts it
// off and flies that row again.
TEST_F(Resume, ARowTornByACrashIsCutOffAndFlownAgain) {
  const fs::path reference = folder("torn_reference");
  const std::string options = "--budget 100";
  ASSERT_EQ(quadtune(tune(options, reference)).exit_code, 0);
  const std::string complete = read(reference / "history.csv");
  for (const std::string& tail : {std::string("half a row"), std::string(300, '\0')}) {
    const fs::path run = folder("torn");
    ASSERT_EQ(quadtune(tune(options, run) + " --test-interrupt-after 30").exit_code, 130);
    const std::string rows = read(run / "history.csv");
    ASSERT_EQ(complete.rfind(rows, 0), 0u);
    const std::string next =
        complete.substr(rows.size(), complete.find('\n', rows.size()) - rows.size());
    std::ofstream(run / "history.csv", std::ios::app | std::ios::binary)
        << (tail == "half a row" ? next.substr(0, next.size() / 2) : tail);
    const CommandResult r = quadtune("tune --resume " + shell_quote(run.string()));
    ASSERT_EQ(r.exit_code, 0) << r.out;
    expect_same_run(reference, run);
  }
}

// A file size limit fails a write as a full disk does (EFBIG for ENOSPC; SIGXFSZ ignored): the
// run stops naming the cause, what its history keeps and how to go on, and the history resumes
// to the uninterrupted run's files.
TEST_F(Resume, AFailedWriteNamesItsCauseAndWhatWasKept) {
  const fs::path reference = folder("full_reference"), run = folder("full");
  const std::string options = "--budget 150 --checkpoint-seconds 0";
  ASSERT_EQ(quadtune(tune(options, reference)).exit_code, 0);
  const std::string command = "trap '' XFSZ; ulimit -f 64; exec " + std::string(QUADTUNE_BINARY) +
                              " " + tune(options, run) + " 2>&1 >/dev/null";
  const CommandResult failed = quadtune::testing::run_shell(command);
  const std::string& out = failed.out;
  EXPECT_EQ(failed.exit_code, 1) << out;
  const long rows = history_rows(run);
  EXPECT_NE(out.find("appending to " + (run / "history.csv").string() +
                     " failed: File too large; "
                     "it keeps the " +
                     std::to_string(rows) + " rows of its last checkpoint"),
            std::string::npos)
      << out;
  EXPECT_NE(out.find("continue it with quadtune tune --resume " + run.string()), std::string::npos)
      << out;
  const CommandResult r = quadtune("tune --resume " + shell_quote(run.string()));
  ASSERT_EQ(r.exit_code, 0) << r.out;
  expect_same_run(reference, run);
}

TEST_F(Resume, AHistoryShorterThanItsSummaryStillResumes) {
  const fs::path reference = folder("short_reference"), run = folder("short");
  const std::string options = "--budget 150";
  ASSERT_EQ(quadtune(tune(options, reference)).exit_code, 0);
  ASSERT_EQ(quadtune(tune(options, run) + " --test-interrupt-after 60").exit_code, 130);
  // Keep the comments, the header row and 12 rows: a summary that counts more.
  std::stringstream in(read(run / "history.csv"));
  std::string kept;
  int rows = -1;
  for (std::string line; std::getline(in, line) && rows < 12;) {
    kept += line + "\n";
    rows += line[0] != '#';
  }
  std::ofstream(run / "history.csv", std::ios::trunc) << kept;
  ASSERT_EQ(history_rows(run), 12);
  const CommandResult r = quadtune("tune --resume " + shell_quote(run.string()));
  ASSERT_EQ(r.exit_code, 0) << r.out;
  expect_same_run(reference, run);
}

TEST_F(Resume, AnEditedHistoryIsARunTimeErrorNamingTheEvaluation) {
  const fs::path run = folder("edited");
  ASSERT_EQ(quadtune(tune("--budget 150", run) + " --test-interrupt-after 40").exit_code, 130);
  const std::string original = read(run / "history.csv");
  // A gain of evaluation 5 changed: the optimiser asks for something else.
  {
    std::stringstream in(original);
    std::string out;
    for (std::string line; std::getline(in, line);) {
      // The last gain, b4, becomes 0.5.
      if (line.rfind("5,", 0) == 0) line = line.substr(0, line.rfind(',') + 1) + "0.5";
      out += line + "\n";
    }
    std::ofstream(run / "history.csv", std::ios::trunc) << out;
    const CommandResult r = quadtune("tune --resume " + shell_quote(run.string()));
    EXPECT_EQ(r.exit_code, 1) << r.out;
    EXPECT_NE(r.out.find("evaluation 5 asks for b4"), std::string::npos) << r.out;
  }
  // The cost of evaluation 5 changed: CMA-ES, answered with it, asks for other points a
  // generation later; the message names the row that is wrong, not the request.
  {
    std::stringstream in(original);
    std::string out;
    for (std::string line; std::getline(in, line);) {
      if (line.rfind("5,", 0) == 0) line = "5,12345" + line.substr(line.find(',', 2));
      out += line + "\n";
    }
    std::ofstream(run / "history.csv", std::ios::trunc) << out;
    const CommandResult r = quadtune("tune --resume " + shell_quote(run.string()));
    EXPECT_EQ(r.exit_code, 1) << r.out;
    EXPECT_NE(r.out.find("evaluation 5 flown again gives cost "), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("where the log holds 12345"), std::string::npos) << r.out;
  }
  // The cost of the last row changed: flying it again tells.
  {
    std::stringstream in(original);
    std::vector<std::string> lines;
    for (std::string line; std::getline(in, line);) lines.push_back(line);
    std::string& last = lines.back();
    const auto comma = last.find(',');
    last = last.substr(0, comma) + ",12345" + last.substr(last.find(',', comma + 1));
    std::string out;
    for (const std::string& line : lines) out += line + "\n";
    std::ofstream(run / "history.csv", std::ios::trunc) << out;
    const CommandResult r = quadtune("tune --resume " + shell_quote(run.string()));
    EXPECT_EQ(r.exit_code, 1) << r.out;
    EXPECT_NE(r.out.find("flown again gives cost"), std::string::npos) << r.out;
  }
  // Other options in config.ini than the history was written with.
  {
    std::ofstream(run / "history.csv", std::ios::trunc) << original;
    std::string config = read(run / "config.ini");
    config.replace(config.find("budget = 150"), 12, "budget = 151");
    std::ofstream(run / "config.ini", std::ios::trunc) << config;
    const CommandResult r = quadtune("tune --resume " + shell_quote(run.string()));
    EXPECT_EQ(r.exit_code, 1) << r.out;
    EXPECT_NE(r.out.find("other options"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("budget = 151"), std::string::npos) << r.out;
    // The advice is a command that works: the run started afresh from its config.ini.
    const std::string advice = "start it afresh, replacing its files: quadtune ";
    const auto at = r.out.find(advice);
    ASSERT_NE(at, std::string::npos) << r.out;
    const std::string command =
        r.out.substr(at + advice.size(), r.out.find('\n', at) - at - advice.size());
    EXPECT_EQ(command, "tune --config '" + (run / "config.ini").string() + "' --out '" +
                           run.string() + "' --overwrite");
    EXPECT_EQ(quadtune(command).exit_code, 0);
    EXPECT_EQ(history_rows(run), 151);
  }
}

// A law's own gains are searched values like the 14: one edited in the history is refused too.
TEST_F(Resume, AnEditedGainOfTheLawsOwnIsARunTimeError) {
  const fs::path run = folder("edited_alpha1");
  ASSERT_EQ(
      quadtune(tune("--budget 150 --controller super-twisting", run) + " --test-interrupt-after 40")
          .exit_code,
      130);
  const std::string edited =
      quadtune::testing::with_field(read(run / "history.csv"), 5, "gain_alpha1", "0.5");
  std::ofstream(run / "history.csv", std::ios::trunc) << edited;
  const CommandResult r = quadtune("tune --resume " + shell_quote(run.string()));
  EXPECT_EQ(r.exit_code, 1) << r.out;
  EXPECT_NE(r.out.find("evaluation 5 asks for alpha1 = "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("where the log holds 0.5"), std::string::npos) << r.out;
}

TEST_F(Resume, ANewRunRefusesAFolderThatHoldsARunUnlessTold) {
  const fs::path finished = folder("finished"), unfinished = folder("unfinished");
  const std::string options = "--budget 40";
  ASSERT_EQ(quadtune(tune(options, finished)).exit_code, 0);
  const std::string history = read(finished / "history.csv");
  const CommandResult again = quadtune(tune(options, finished));
  EXPECT_EQ(again.exit_code, 2) << again.out;
  EXPECT_NE(again.out.find("'" + finished.string() + "': the folder holds a finished run"),
            std::string::npos)
      << again.out;
  EXPECT_NE(again.out.find("--overwrite"), std::string::npos) << again.out;
  EXPECT_EQ(read(finished / "history.csv"), history);  // Untouched.
  EXPECT_EQ(quadtune(tune("--budget 30", finished) + " --overwrite").exit_code, 0);
  EXPECT_EQ(history_rows(finished), 30);

  ASSERT_EQ(quadtune(tune(options, unfinished) + " --test-interrupt-after 20").exit_code, 130);
  const CommandResult onto = quadtune(tune(options, unfinished));
  EXPECT_EQ(onto.exit_code, 2) << onto.out;
  EXPECT_NE(onto.out.find("holds an unfinished run; continue it with quadtune tune --resume"),
            std::string::npos)
      << onto.out;
  EXPECT_EQ(quadtune("tune --resume " + shell_quote(unfinished.string())).exit_code, 0);
  EXPECT_EQ(history_rows(unfinished), 40);
}

// SIGTERM (twice) from outside, sent while the run waits before its fourth batch (the start
// gains' flights that set the tracking scales and the published set's come first, then one
// generation, checkpointed): QUADTUNE_TEST_HOLD_BEFORE_BATCH (apps/quadtune/main.cc) holds it there
// until the test lets it go, so that the run cannot finish before the signal however loaded the
// machine.
TEST_F(Resume, SigtermFromOutside) {
  const fs::path reference = folder("sigterm_reference"), run = folder("sigterm");
  const fs::path go = run.parent_path() / "sigterm.go", held = go.string() + ".held";
  fs::remove(go);
  fs::remove(held);
  const std::string options = "--budget 1500";
  ASSERT_EQ(quadtune(tune(options, reference)).exit_code, 0);
  const std::string command = "QUADTUNE_TEST_HOLD_BEFORE_BATCH=4:" + shell_quote(go.string()) +
                              " exec " + std::string(QUADTUNE_BINARY) + " " + tune(options, run) +
                              " --checkpoint-seconds 0 >/dev/null 2>&1";
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    execl("/bin/sh", "sh", "-c", command.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (!fs::exists(held) && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  ASSERT_TRUE(fs::exists(held)) << "the run never reached its fourth batch";
  const long checkpointed = history_rows(run);
  EXPECT_GT(checkpointed, 0);
  kill(pid, SIGTERM);
  kill(pid, SIGTERM);  // A second signal does not cut the writes short.
  std::ofstream(go) << "go\n";
  int status = 0;
  waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFEXITED(status)) << "killed by signal " << WTERMSIG(status);
  EXPECT_EQ(WEXITSTATUS(status), 143);
  // The batch that was held, flown and written; the run stopped long before its end.
  EXPECT_GT(history_rows(run), checkpointed);
  EXPECT_LT(history_rows(run), history_rows(reference));
  EXPECT_NE(read(run / "summary.json").find("\"signal\": \"SIGTERM\""), std::string::npos);
  const CommandResult r = quadtune("tune --resume " + shell_quote(run.string()));
  ASSERT_EQ(r.exit_code, 0) << r.out;
  expect_same_run(reference, run);
}

}  // namespace
