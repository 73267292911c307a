#include "session/run_lock.h"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <stdexcept>

#include <fmt/format.h>
#include <fmt/ostream.h>

#include "io/usage_error.h"

namespace quadtune {

namespace {

// The pid a lock file holds, or "" (empty: released, or written by nothing).
std::string held_pid(int fd) {
  char buffer[32] = {};
  const ssize_t n = pread(fd, buffer, sizeof buffer - 1, 0);
  std::string text = n > 0 ? std::string(buffer, static_cast<std::size_t>(n)) : "";
  while (!text.empty() && (text.back() == '\n' || text.back() == ' ')) text.pop_back();
  return text;
}

bool same_file(int fd, const std::string& path) {
  struct stat open_file {
  }, named{};
  return fstat(fd, &open_file) == 0 && stat(path.c_str(), &named) == 0 &&
         open_file.st_dev == named.st_dev && open_file.st_ino == named.st_ino;
}

}  // namespace

RunLock::RunLock(const std::string& lock_path, const std::string& what, const std::string& command,
                 std::ostream& err)
    : path_(lock_path) {
  // The holder unlinks the file when it ends, so a file opened just before that is no longer the
  // lock: try again on the file the path names now.
  for (int attempt = 0; attempt < 100; ++attempt) {
    const int fd = open(path_.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    if (fd < 0) {
      throw std::runtime_error(fmt::format("cannot lock {}: cannot open {} ({})", quote(what),
                                           path_, std::strerror(errno)));
    }
    if (flock(fd, LOCK_EX | LOCK_NB) != 0) {
      const int error = errno;
      const std::string pid = held_pid(fd);
      close(fd);
      if (error == EWOULDBLOCK) {
        throw std::runtime_error(fmt::format(
            "{} is in use by another quadtune (pid {}), which holds its lock {}; wait for it to "
            "end, or give another output",
            quote(what), pid.empty() ? "unknown" : pid, path_));
      }
      throw std::runtime_error(
          fmt::format("cannot lock {}: {} ({})", quote(what), path_, std::strerror(error)));
    }
    if (!same_file(fd, path_)) {
      close(fd);
      continue;
    }
    const std::string stale = held_pid(fd);
    if (!stale.empty()) {
      fmt::print(err,
                 "quadtune {}: warning: taking over the lock of {} from pid {}, which ended "
                 "without releasing it\n",
                 command, quote(what), stale);
    }
    const std::string mine = fmt::format("{}\n", getpid());
    if (ftruncate(fd, 0) != 0 ||
        pwrite(fd, mine.data(), mine.size(), 0) != static_cast<ssize_t>(mine.size())) {
      const int error = errno;
      close(fd);
      throw std::runtime_error(fmt::format("cannot lock {}: cannot write {} ({})", quote(what),
                                           path_, std::strerror(error)));
    }
    fd_ = fd;
    return;
  }
  throw std::runtime_error(
      fmt::format("cannot lock {}: {} keeps being replaced", quote(what), path_));
}

RunLock::~RunLock() {
  if (fd_ < 0) return;
  // Unlinked while still locked, so that a run waiting on the old file sees it replaced.
  unlink(path_.c_str());
  close(fd_);
}

void refuse_a_folder_in_use(const std::string& file) {
  const std::string dir = std::filesystem::path(file).parent_path().string();
  const std::string lock = folder_lock_path(dir.empty() ? "." : dir);
  const int fd = open(lock.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return;  // No run has locked the folder (or it ended and removed its lock).
  if (flock(fd, LOCK_SH | LOCK_NB) == 0) {
    flock(fd, LOCK_UN);  // A lock file left by a run that ended.
    close(fd);
    return;
  }
  const std::string pid = held_pid(fd);
  close(fd);
  throw std::runtime_error(fmt::format(
      "{} is in {}, which is in use by another quadtune (pid {}) that holds its lock {}; wait for "
      "it to end, or write elsewhere",
      quote(file), quote(dir.empty() ? "." : dir), pid.empty() ? "unknown" : pid, lock));
}

std::string folder_lock_path(const std::string& dir) { return dir + "/.quadtune-lock"; }

std::string file_lock_path(const std::string& file) {
  const std::filesystem::path p(file);
  return (p.parent_path() / fmt::format(".{}.quadtune-lock", p.filename().string())).string();
}

}  // namespace quadtune
