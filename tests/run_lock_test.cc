// The lock on a run's output: a second tune, pareto or sweep into an output in use fails at once
// (exit 1, naming the output and the holder's pid), and the lock file a killed run left behind is
// taken over with a warning.
#include "session/run_lock.h"

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>
#include <spawn.h>

#include "session/run_folder.h"
#include "tests/run_quadtune.h"

extern char** environ;

namespace {

namespace fs = std::filesystem;
using quadtune::testing::CommandResult;
using quadtune::testing::read_file_bytes;

CommandResult quadtune(const std::string& args) {
  return quadtune::testing::run_quadtune(args, quadtune::testing::Captured::kStderrOnly);
}

fs::path folder(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / "quadtune_run_lock_test" / name;
  fs::remove_all(dir);
  fs::create_directories(dir.parent_path());
  return dir;
}

// A tune on a 3 s design-plant flight, one training plant.
std::string tune_args(const fs::path& out, long budget) {
  return "tune --plant design --hold 2 --waypoints '0,0,0,0; 1,0,0,0.3' --scenarios 1 "
         "--validation-plants 1 --threads 1 --budget " +
         std::to_string(budget) + " --out '" + out.string() + "'";
}

// The pid of a process that has ended (so that no live process can have it for a while).
pid_t pid_of_an_ended_process() {
  const pid_t pid = fork();
  if (pid == 0) _exit(0);
  int status = 0;
  waitpid(pid, &status, 0);
  return pid;
}

TEST(RunLock, ASecondTuneIntoAFolderInUseFailsAtOnceNamingTheHolder) {
  const fs::path dir = folder("tune");
  // The first run: long enough to be running when the second starts; stopped by SIGTERM.
  const std::string binary = QUADTUNE_BINARY;
  const std::string out = dir.string();
  const char* argv[] = {binary.c_str(), "tune",    "--plant",     "design",
                        "--hold",       "2",       "--waypoints", "0,0,0,0; 1,0,0,0.3",
                        "--scenarios",  "1",       "--threads",   "1",
                        "--budget",     "1000000", "--out",       out.c_str(),
                        nullptr};
  pid_t first = 0;
  ASSERT_EQ(
      posix_spawn(&first, binary.c_str(), nullptr, nullptr, const_cast<char**>(argv), environ), 0);
  const fs::path lock = dir / ".quadtune-lock";
  const std::string holder = std::to_string(first) + "\n";
  for (int i = 0; i < 200 && read_file_bytes(lock) != holder; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  ASSERT_EQ(read_file_bytes(lock), holder) << "the first run never took the lock";

  const auto start = std::chrono::steady_clock::now();
  const CommandResult second = quadtune(tune_args(dir, 20) + " --overwrite");
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_EQ(second.exit_code, 1) << second.out;
  EXPECT_NE(second.out.find("'" + out + "' is in use"), std::string::npos) << second.out;
  EXPECT_NE(second.out.find("pid " + std::to_string(first)), std::string::npos) << second.out;
  EXPECT_LT(seconds, 5.0) << "the second run did not fail at once";
  // So does a resume of the folder while the run writes it.
  const CommandResult resume = quadtune("tune --resume '" + out + "'");
  EXPECT_EQ(resume.exit_code, 1) << resume.out;
  EXPECT_NE(resume.out.find("in use"), std::string::npos) << resume.out;

  kill(first, SIGTERM);
  int status = 0;
  ASSERT_EQ(waitpid(first, &status, 0), first);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 143);
  EXPECT_FALSE(fs::exists(lock)) << "the lock outlived its run";
  // Released: the folder can be resumed now.
  const CommandResult after = quadtune("tune --resume '" + out + "' --test-interrupt-after 1");
  EXPECT_EQ(after.exit_code, 130) << after.out;
}

TEST(RunLock, AStaleLockOfAnEndedProcessIsTakenOverWithAWarning) {
  const fs::path dir = folder("stale");
  fs::create_directories(dir);
  const pid_t dead = pid_of_an_ended_process();
  std::ofstream(dir / ".quadtune-lock") << dead << "\n";
  const CommandResult r = quadtune(tune_args(dir, 10));
  EXPECT_EQ(r.exit_code, 0) << r.out;
  EXPECT_NE(r.out.find("warning: taking over the lock of '" + dir.string() + "' from pid " +
                       std::to_string(dead)),
            std::string::npos)
      << r.out;
  EXPECT_FALSE(fs::exists(dir / ".quadtune-lock"));
}

// Runs started together into one folder: each checks that it can write there, then the folder's
// lock decides. A check that one run's clearing of the folder (remove_stale_temporaries, once it
// holds the lock) can undo would fail the others with a message of its own instead.
TEST(RunLock, AWriteCheckSurvivesAnotherRunClearingTheFolder) {
  const fs::path dir = folder("write_check");
  fs::create_directories(dir);
  std::atomic<bool> done = false;
  std::thread clearing([&] {
    while (!done) quadtune::remove_stale_temporaries(dir.string(), {"history.csv"});
  });
  std::string failure;
  for (int i = 0; i < 500 && failure.empty(); ++i) {
    try {
      quadtune::prepare_output_folder(dir.string());
    } catch (const std::exception& e) {
      failure = e.what();
    }
  }
  done = true;
  clearing.join();
  EXPECT_EQ(failure, "");
}

TEST(RunLock, OfThreeTunesStartedAtOnceTheLockDecides) {
  const fs::path dir = folder("three");
  std::vector<std::thread> starts;
  CommandResult results[3];
  for (int k = 0; k < 3; ++k) {
    starts.emplace_back([&, k] { results[k] = quadtune(tune_args(dir, 3000)); });
  }
  for (std::thread& t : starts) t.join();
  int ran = 0;
  for (const CommandResult& r : results) {
    ran += r.exit_code == 0;
    if (r.exit_code == 0) continue;
    // Refused by the lock, or (started after the first had finished) by the finished run.
    const bool in_use =
        r.exit_code == 1 && r.out.find("is in use by another quadtune (pid ") != std::string::npos;
    const bool finished =
        r.exit_code == 2 && r.out.find("holds a finished run") != std::string::npos;
    EXPECT_TRUE(in_use || finished) << r.exit_code << ": " << r.out;
  }
  EXPECT_EQ(ran, 1);
}

// A command that writes one file does not write it into the folder of a run in progress (a
// sweep's table over a running tune's history.csv), --overwrite or not.
TEST(RunLock, EveryCommandThatWritesAFileRefusesAFolderInUse) {
  const fs::path dir = folder("single_files");
  fs::create_directories(dir);
  std::ostringstream warnings;
  const quadtune::RunLock held(quadtune::folder_lock_path(dir.string()), dir.string(), "test",
                               warnings);
  const std::string in = (dir / "history.csv").string();
  const std::string flight = " --plant design --hold 0 --waypoints '0,0,0,0; 0.2,0,0,0.1'";
  for (const std::string& command :
       {"simulate --trace " + in + flight, "sweep --vary kd=1,2 --out " + in + flight,
        "export --format json --out " + in, "pareto --pick " + dir.string() + " --out " + in,
        "identify --trace " + in + " --out " + in}) {
    const CommandResult r = quadtune(command + " --overwrite");
    EXPECT_EQ(r.exit_code, 1) << command << "\n" << r.out;
    EXPECT_NE(r.out.find("'" + in + "' is in '" + dir.string() +
                         "', which is in use by another quadtune (pid " + std::to_string(getpid())),
              std::string::npos)
        << command << "\n"
        << r.out;
  }
  EXPECT_FALSE(fs::exists(in));
}

TEST(RunLock, ParetoAndSweepRefuseAnOutputInUse) {
  const fs::path dir = folder("pareto_sweep");
  fs::create_directories(dir);
  std::ostringstream warnings;
  {
    const quadtune::RunLock held(quadtune::folder_lock_path(dir.string()), dir.string(), "test",
                                 warnings);
    const CommandResult pareto =
        quadtune("pareto --scenarios 1 --population 8 --generations 1 --plot=false --out '" +
                 dir.string() + "'");
    EXPECT_EQ(pareto.exit_code, 1) << pareto.out;
    EXPECT_NE(pareto.out.find("pid " + std::to_string(getpid())), std::string::npos) << pareto.out;
  }
  const std::string table = (dir / "table.csv").string();
  {
    const quadtune::RunLock held(quadtune::file_lock_path(table), table, "test", warnings);
    const CommandResult sweep = quadtune("sweep --vary kd=1:2:2 --hold 0.5 --out '" + table + "'");
    EXPECT_EQ(sweep.exit_code, 1) << sweep.out;
    EXPECT_NE(sweep.out.find("'" + table + "' is in use"), std::string::npos) << sweep.out;
    EXPECT_FALSE(fs::exists(table));
  }
  // Another table in the same folder is not locked by it, and the lock goes with its run.
  const CommandResult other =
      quadtune("sweep --vary kd=1:2:2 --hold 0.5 --out '" + (dir / "other.csv").string() + "'");
  EXPECT_EQ(other.exit_code, 0) << other.out;
  EXPECT_TRUE(warnings.str().empty()) << warnings.str();
}

}  // namespace
