// What the binary was built from, stamped into every CSV and JSON it writes. The definitions are
// generated at every build (cmake/write_build_info.cmake).
#pragma once

namespace quadtune {
// `git describe --always --dirty --abbrev=12` of the source tree when it was built.
extern const char* const kGitRevision;
// The project version of CMakeLists.txt.
extern const char* const kVersion;
}  // namespace quadtune
