// AtomicFile: the new file reaches the disk before its name does (fsync of the file before the
// rename, of the folder after it), a failed write names its cause and keeps the previous file,
// and a target that is not a regular file (a FIFO, a device) is written in place, never replaced.
#include "core/atomic_file.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

namespace {

namespace fs = std::filesystem;

// What each fsync(2) of this process synced: the path its descriptor names, and the target's
// contents at that moment.
struct Sync {
  std::string path;
  std::string target_contents;
};
std::vector<Sync>* recorded_syncs = nullptr;
std::string watched_target;

std::string read(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

}  // namespace

// The executable's own fsync, which the library's calls bind to: it records, then syncs.
extern "C" int fsync(int fd) {
  if (recorded_syncs != nullptr) {
    char name[4096] = {};
    const std::string link = "/proc/self/fd/" + std::to_string(fd);
    const ssize_t n = readlink(link.c_str(), name, sizeof name - 1);
    recorded_syncs->push_back({n > 0 ? std::string(name, n) : "?", read(watched_target)});
  }
  return static_cast<int>(syscall(SYS_fsync, fd));
}

namespace {

fs::path scratch(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / "quadtune_atomic_file_test" / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return fs::canonical(dir);
}

TEST(AtomicFile, SyncsTheNewFileBeforeTheRenameAndTheFolderAfterIt) {
  const fs::path dir = scratch("sync");
  const fs::path target = dir / "history.csv";
  std::ofstream(target) << "old\n";
  std::vector<Sync> syncs;
  recorded_syncs = &syncs;
  watched_target = target.string();
  quadtune::write_file_atomically(target.string(), "new\n");
  recorded_syncs = nullptr;
  ASSERT_EQ(syncs.size(), 2u);
  // The temporary file, while the target still held the old contents.
  EXPECT_EQ(syncs[0].path.rfind(target.string() + ".tmp-", 0), 0u) << syncs[0].path;
  EXPECT_EQ(syncs[0].target_contents, "old\n");
  // The folder, once the rename had put the new file in place.
  EXPECT_EQ(syncs[1].path, dir.string());
  EXPECT_EQ(syncs[1].target_contents, "new\n");
  EXPECT_EQ(read(target), "new\n");
}

// A file size limit makes write(2) fail with EFBIG as a full disk makes it fail with ENOSPC: the
// message names the cause and what was kept.
TEST(AtomicFile, AFailedWriteNamesItsCauseAndKeepsThePreviousFile) {
  const fs::path dir = scratch("full");
  const fs::path target = dir / "summary.json";
  std::ofstream(target) << "previous\n";
  rlimit saved{};
  ASSERT_EQ(getrlimit(RLIMIT_FSIZE, &saved), 0);
  rlimit small = saved;
  small.rlim_cur = 4096;
  const auto previous_handler = signal(SIGXFSZ, SIG_IGN);  // EFBIG, not a signal.
  ASSERT_EQ(setrlimit(RLIMIT_FSIZE, &small), 0);
  std::string message;
  try {
    quadtune::write_file_atomically(target.string(), std::string(1 << 20, 'x'));
  } catch (const std::runtime_error& e) {
    message = e.what();
  }
  setrlimit(RLIMIT_FSIZE, &saved);
  signal(SIGXFSZ, previous_handler);
  EXPECT_NE(message.find("writing " + target.string() + " failed: " + std::strerror(EFBIG) +
                         "; the previous " + target.string() + " is kept"),
            std::string::npos)
      << message;
  EXPECT_EQ(read(target), "previous\n");
  EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator()), 1)
      << "the temporary file was left behind";
}

TEST(AtomicFile, AFifoIsWrittenInPlaceNotReplaced) {
  const fs::path fifo = scratch("fifo") / "out.json";
  ASSERT_EQ(mkfifo(fifo.c_str(), 0600), 0) << std::strerror(errno);
  // A reader first, so that the writer's open does not wait for one.
  const int reader = open(fifo.c_str(), O_RDONLY | O_NONBLOCK);
  ASSERT_GE(reader, 0) << std::strerror(errno);
  quadtune::write_file_atomically(fifo.string(), "{\"kp\": 40.0}\n");
  char buffer[64] = {};
  const ssize_t n = ::read(reader, buffer, sizeof buffer - 1);
  close(reader);
  EXPECT_EQ(std::string(buffer, n > 0 ? n : 0), "{\"kp\": 40.0}\n");
  EXPECT_TRUE(fs::is_fifo(fifo)) << "replaced by a regular file";
}

TEST(AtomicFile, AFolderIsRefusedNamingIt) {
  const fs::path dir = scratch("folder");
  try {
    quadtune::AtomicFile file(dir.string());
    ADD_FAILURE();
  } catch (const std::runtime_error& e) {
    EXPECT_EQ(std::string(e.what()), "cannot write " + dir.string() + ": it is a folder");
  }
}

}  // namespace
