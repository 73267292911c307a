// A lock on a run's output, so that two runs cannot write one folder (or one sweep table) at the
// same time: each would replace the other's files with its own, checkpoint by checkpoint.
//
// The lock is a file holding the holder's pid, locked with flock(2). The kernel drops a flock
// when its process ends, however it ends, so a lock file left by a killed run is stale by
// construction: the next run takes it over and says so. flock works on local file systems and,
// through Linux's emulation with fcntl locks, on NFS, where a cluster's run folders live.
#pragma once

#include <ostream>
#include <string>

namespace quadtune {

class RunLock {
 public:
  // Takes the lock file `lock_path` for `command`, which writes `what` (a folder or a file, named
  // in the messages). Throws std::runtime_error ("OUT is in use by quadtune (pid N) ...") when
  // another live process holds it; a lock file left by a process that ended is taken over with a
  // warning on `err`.
  RunLock(const std::string& lock_path, const std::string& what, const std::string& command,
          std::ostream& err);
  ~RunLock();
  RunLock(const RunLock&) = delete;
  RunLock& operator=(const RunLock&) = delete;

 private:
  std::string path_;
  int fd_ = -1;
};

// For a command that writes one file into a folder (simulate --trace, sweep --out, ...): throws
// std::runtime_error ("FILE is in DIR, which is in use by quadtune (pid N) ...") when another
// process holds the lock of that folder, a tune or a pareto run writing its files there. It takes
// no lock itself, so that commands writing files of their own into one folder do not exclude
// each other; a run started in the instant of the look (a shared flock, released at once) is
// refused as if the folder were in use.
void refuse_a_folder_in_use(const std::string& file);

// The lock of a run folder (tune, pareto): DIR/.quadtune-lock.
std::string folder_lock_path(const std::string& dir);
// The lock of a single output file (sweep): a hidden file beside it, so that sweeps into one
// folder of tables, each writing its own file, do not exclude each other.
std::string file_lock_path(const std::string& file);

}  // namespace quadtune
