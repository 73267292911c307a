// Files that are either complete or absent: written to a temporary name beside the target and
// renamed over it on commit(), so a crash or an interrupt at any point leaves the previous
// complete file (rename(2) replaces atomically on POSIX file systems). The new file is synced to
// the disk before the rename and the folder after it: without the first sync a file system that
// orders metadata before data (XFS, btrfs, NFS) may replay the rename after a crash and show an
// empty or partial file under the target's name; without the second the rename itself may be
// lost.
//
// A target that exists and is not a regular file (a device such as /dev/null or /dev/stdout, a
// FIFO) is written in place, as the user named it: renaming over it would replace the device
// with a regular file (as root, for /dev/null). Such a write is not atomic. A folder is refused.
//
// Every error names the file, the cause (errno's text, such as "No space left on device") and
// what was kept.
#pragma once

#include <memory>
#include <ostream>
#include <string>

namespace quadtune {

class AtomicFile {
 public:
  // Opens "<path>.tmp-<pid>" for writing (or `path` itself, see above); throws
  // std::runtime_error naming the path and the cause if it cannot.
  explicit AtomicFile(std::string path);
  // Without commit() the temporary file is removed and the target is untouched.
  ~AtomicFile();
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  std::ostream& stream() { return stream_; }
  // Writes out, syncs, closes and renames over the target, then syncs the folder; throws
  // std::runtime_error on any failure, the target then as it was.
  void commit();

 private:
  class Buffer;
  // "the previous FILE is kept" or "FILE was not written": what a failure leaves.
  std::string kept() const;

  std::string path_;
  std::string temporary_path_;  // Empty when the target is written in place.
  bool target_existed_ = false;
  int fd_ = -1;
  std::unique_ptr<Buffer> buffer_;
  std::ostream stream_;
  bool committed_ = false;
};

// Writes `contents` to `path` atomically.
void write_file_atomically(const std::string& path, const std::string& contents);

}  // namespace quadtune
