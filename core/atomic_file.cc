#include "core/atomic_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <stdexcept>
#include <streambuf>
#include <vector>

#include <fmt/format.h>

namespace quadtune {

namespace {

// write(2) of all `size` bytes, through interrupts and short writes; false with errno set.
bool write_all(int fd, const char* data, std::size_t size) {
  while (size > 0) {
    const ssize_t n = ::write(fd, data, size);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return false;
    data += n;
    size -= static_cast<std::size_t>(n);
  }
  return true;
}

// fsync(2) of the folder that holds `path`, so that a rename into it reaches the disk. A file
// system that cannot sync a folder (EINVAL: some FUSE and network file systems) has nothing more
// to do.
int sync_folder_of(const std::string& path) {
  const std::string parent = std::filesystem::path(path).parent_path().string();
  const int fd = ::open(parent.empty() ? "." : parent.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) return errno;
  const int error = ::fsync(fd) == 0 || errno == EINVAL ? 0 : errno;
  ::close(fd);
  return error;
}

}  // namespace

// An output buffer on the file descriptor that keeps the errno of the first failed write, which
// std::ofstream drops: a full disk is then named as such.
class AtomicFile::Buffer : public std::streambuf {
 public:
  explicit Buffer(int fd) : fd_(fd), data_(std::size_t{1} << 16) { reset(); }

  // Writes out what is buffered; false once a write has failed (error() says why).
  bool drain() {
    if (error_ != 0) return false;
    if (!write_all(fd_, pbase(), static_cast<std::size_t>(pptr() - pbase()))) {
      error_ = errno != 0 ? errno : EIO;
      return false;
    }
    reset();
    return true;
  }
  int error() const { return error_; }

 protected:
  int_type overflow(int_type c) override {
    if (!drain()) return traits_type::eof();
    if (!traits_type::eq_int_type(c, traits_type::eof())) {
      *pptr() = traits_type::to_char_type(c);
      pbump(1);
    }
    return traits_type::not_eof(c);
  }
  int sync() override { return drain() ? 0 : -1; }

 private:
  void reset() { setp(data_.data(), data_.data() + data_.size()); }

  int fd_;
  std::vector<char> data_;
  int error_ = 0;
};

AtomicFile::AtomicFile(std::string path) : path_(std::move(path)), stream_(nullptr) {
  struct stat target {};
  target_existed_ = ::stat(path_.c_str(), &target) == 0;
  if (target_existed_ && S_ISDIR(target.st_mode)) {
    throw std::runtime_error(fmt::format("cannot write {}: it is a folder", path_));
  }
  if (target_existed_ && !S_ISREG(target.st_mode)) {
    fd_ = ::open(path_.c_str(), O_WRONLY | O_CLOEXEC);
  } else {
    temporary_path_ = fmt::format("{}.tmp-{}", path_, ::getpid());
    fd_ = ::open(temporary_path_.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0666);
  }
  if (fd_ < 0) {
    throw std::runtime_error(fmt::format("cannot write {}: {}", path_, std::strerror(errno)));
  }
  buffer_ = std::make_unique<Buffer>(fd_);
  stream_.rdbuf(buffer_.get());
}

AtomicFile::~AtomicFile() {
  if (fd_ >= 0) ::close(fd_);
  if (!committed_ && !temporary_path_.empty()) ::unlink(temporary_path_.c_str());
}

std::string AtomicFile::kept() const {
  if (temporary_path_.empty()) return fmt::format("{} may hold part of it", path_);
  return target_existed_ ? fmt::format("the previous {} is kept", path_)
                         : fmt::format("{} was not written", path_);
}

void AtomicFile::commit() {
  committed_ = true;  // From here on this function removes the temporary file itself.
  auto fail = [&](const char* what, int error) {
    if (fd_ >= 0) ::close(fd_);
    fd_ = -1;
    if (!temporary_path_.empty()) ::unlink(temporary_path_.c_str());
    throw std::runtime_error(
        fmt::format("{} {} failed: {}; {}", what, path_, std::strerror(error), kept()));
  };
  if (!buffer_->drain() || !stream_)
    fail("writing", buffer_->error() != 0 ? buffer_->error() : EIO);
  // A device written in place has no contents of its own to sync (/dev/null refuses fsync).
  if (!temporary_path_.empty() && ::fsync(fd_) != 0) fail("writing", errno);
  const int fd = fd_;
  fd_ = -1;
  if (::close(fd) != 0 && errno != EINTR) fail("writing", errno);  // NFS reports here.
  if (temporary_path_.empty()) return;
  if (::rename(temporary_path_.c_str(), path_.c_str()) != 0) fail("replacing", errno);
  if (const int error = sync_folder_of(path_); error != 0) {
    throw std::runtime_error(fmt::format(
        "syncing the folder of {} failed: {}; {} is written, but a crash may still undo that",
        path_, std::strerror(error), path_));
  }
}

void write_file_atomically(const std::string& path, const std::string& contents) {
  AtomicFile file(path);
  file.stream() << contents;
  file.commit();
}

}  // namespace quadtune
