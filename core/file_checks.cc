#include "core/file_checks.h"

#include <errno.h>
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cstring>

namespace quadtune {

std::string unreadable_file_reason(const std::string& path) {
  struct stat target {};
  if (::stat(path.c_str(), &target) != 0) {
    const int error = errno;
    struct stat link {};
    if (error == ENOENT && ::lstat(path.c_str(), &link) == 0 && S_ISLNK(link.st_mode)) {
      return "is a symbolic link to nothing";
    }
    if (error == ENOENT || error == ENOTDIR) return "does not exist";
    if (error == ELOOP) return "cannot be read: it is a loop of symbolic links";
    return std::string("cannot be read: ") + std::strerror(error);
  }
  if (S_ISDIR(target.st_mode)) return "is a folder, not a file";
  const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) return std::string("cannot be read: ") + std::strerror(errno);
  ::close(fd);
  return "";
}

}  // namespace quadtune
