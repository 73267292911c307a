// Why a file named on the command line or in a config cannot be read, said before it is opened: a
// stream that fails to open, or opens a folder and reads nothing, says neither why nor what.
#pragma once

#include <string>

namespace quadtune {

// Why the file at `path` cannot be opened for reading, or "" when it can: "does not exist",
// "is a folder, not a file", "is a symbolic link to nothing" (a dangling link), "cannot be read:
// it is a loop of symbolic links", or "cannot be read: " and the system's reason ("Permission
// denied"). A device or FIFO can be read (it is opened without waiting for a writer).
std::string unreadable_file_reason(const std::string& path);

}  // namespace quadtune
