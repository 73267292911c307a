// quadtune identify through the binary: a fit that does not match its record is printed but not
// written as a plant file unless --force; the output is checked before the fit, and a fit whose
// file cannot be written is still printed.
#include <cstdlib>
#include <filesystem>
#include <string>

#include <gtest/gtest.h>

#include "tests/run_quadtune.h"

namespace {

namespace fs = std::filesystem;
using quadtune::testing::CommandResult;
using quadtune::testing::read_file_bytes;
using quadtune::testing::run_quadtune;

// A folder of the running test's own: ctest runs each test in a process of its own, two at a time
// under -j2, and a test that lists its folder must not see another's files being written there
// (a trace's temporary file while simulate writes it).
fs::path scratch() {
  const auto* test = ::testing::UnitTest::GetInstance()->current_test_info();
  const fs::path dir =
      fs::temp_directory_path() / (std::string("quadtune_identify_cli_") + test->name());
  fs::create_directories(dir);
  return dir;
}

// An 8.5 s flight of crazys, with `mismatch` (simulate's options) between it and crazys.
std::string trace(const std::string& name, const std::string& mismatch) {
  const std::string path = (scratch() / name).string();
  fs::remove(path);
  const CommandResult r =
      run_quadtune("simulate --waypoints '0,0,0,0; 2,0,0,1; 5,1,0,1; 8,1,1,1.3' --hold 0.5 " +
                   mismatch + " --trace " + path);
  EXPECT_EQ(r.exit_code, 0) << r.out;
  return path;
}

// Every third window of every third: fast, and enough for a few parameters.
const std::string kFast = " --stride 189";

TEST(IdentifyCli, AFitThatDoesNotMatchItsRecordIsPrintedButWrittenOnlyWithForce) {
  const std::string record =
      trace("heavier.csv", "--mass-scale 1.15 --motor-time-constant-scale 1.3");
  const std::string plant = (scratch() / "mismatched.ini").string();
  fs::remove(plant);
  const std::string identify = "identify --trace " + record +
                               " --fit inertia,drag --max-iterations 4" + kFast + " --out " + plant;
  const CommandResult refused = run_quadtune(identify);
  EXPECT_EQ(refused.exit_code, 1) << refused.out;
  EXPECT_NE(refused.out.find("\ninertia-zz "), std::string::npos) << refused.out;  // The values.
  EXPECT_NE(refused.out.find("model mismatch: the velocity (m/s) residuals"), std::string::npos)
      << refused.out;
  EXPECT_NE(refused.out.find("quadtune identify: failed: " + plant +
                             " not written: the fitted plant does not match the record"),
            std::string::npos)
      << refused.out;
  EXPECT_NE(refused.out.find("--force writes it anyway"), std::string::npos) << refused.out;
  EXPECT_FALSE(fs::exists(plant));
  for (const auto& entry : fs::directory_iterator(scratch())) {
    EXPECT_EQ(entry.path().string().find(".tmp-"), std::string::npos) << entry.path();
  }
  const CommandResult forced = run_quadtune(identify + " --force");
  EXPECT_EQ(forced.exit_code, 0) << forced.out;
  EXPECT_NE(read_file_bytes(plant).find("# written with --force despite a model mismatch: "),
            std::string::npos);
}

TEST(IdentifyCli, AnOutputThatCannotBeWrittenIsRefusedBeforeTheFit) {
  const CommandResult r = run_quadtune("identify --trace " + trace("crazys.csv", "") + kFast +
                                       " --fit mass --out /nonexistent/folder/plant.ini");
  EXPECT_EQ(r.exit_code, 2) << r.out;
  EXPECT_NE(r.out.find("option 'out' = '/nonexistent/folder/plant.ini': cannot write"),
            std::string::npos)
      << r.out;
  EXPECT_EQ(r.out.find("quadtune identify: trace"), std::string::npos) << "it fitted first";
}

// A file size limit of 0 fails the plant file's write after the fit, as a full disk would.
TEST(IdentifyCli, AFitIsPrintedEvenWhenItsFileCannotBeWritten) {
  const std::string record = trace("crazys_full.csv", "");
  const std::string plant = (scratch() / "full.ini").string();
  fs::remove(plant);
  const std::string command = "trap '' XFSZ; ulimit -f 0; exec " + std::string(QUADTUNE_BINARY) +
                              " identify --trace " + record + kFast + " --fit mass --out " + plant +
                              " 2>&1";
  const std::string out = quadtune::testing::run_shell(command).out;
  EXPECT_NE(out.find("\nmass "), std::string::npos) << out;  // The fit, printed.
  EXPECT_NE(out.find("writing " + plant + " failed: File too large"), std::string::npos) << out;
  EXPECT_FALSE(fs::exists(plant));
}

// On a terminal (script(1) gives the command one) the fit shows its progress on stderr, as tune
// does; in a pipe it does not.
TEST(IdentifyCli, ShowsItsProgressOnATerminal) {
  if (std::system("command -v script >/dev/null 2>&1") != 0) GTEST_SKIP() << "no script(1)";
  const std::string identify = std::string(QUADTUNE_BINARY) + " identify --trace " +
                               trace("heavier_terminal.csv", "--mass-scale 1.15") + kFast +
                               " --fit mass";
  const std::string out =
      quadtune::testing::run_shell("script -qec '" + identify + "' /dev/null").out;
  EXPECT_NE(out.find("\r  solve 1 of 2, iteration 1 (at most 100), cost "), std::string::npos)
      << out;
  EXPECT_NE(out.find(" for this solve"), std::string::npos) << out;
  const CommandResult piped = run_quadtune(identify.substr(identify.find(" identify") + 1));
  EXPECT_EQ(piped.out.find("solve 1 of 2"), std::string::npos) << piped.out;
}

}  // namespace
