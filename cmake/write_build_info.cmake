# Writes OUTPUT, the definitions of core/build_info.h, with the revision `git describe` gives now.
# Run at every build (cli/CMakeLists.txt), so a commit after the configure step shows in the
# binary; the file is rewritten only when its text changes, so an unchanged revision rebuilds
# nothing.
execute_process(
  COMMAND git describe --always --dirty --abbrev=12
  WORKING_DIRECTORY ${SOURCE_DIR}
  OUTPUT_VARIABLE revision
  OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT revision)
  set(revision "unknown")
endif()
set(text "// Generated at build time by cmake/write_build_info.cmake.
#include \"core/build_info.h\"

namespace quadtune {
const char* const kGitRevision = \"${revision}\";
const char* const kVersion = \"${VERSION}\";
}  // namespace quadtune
")
set(old "")
if(EXISTS ${OUTPUT})
  file(READ ${OUTPUT} old)
endif()
if(NOT old STREQUAL text)
  file(WRITE ${OUTPUT} "${text}")
endif()
