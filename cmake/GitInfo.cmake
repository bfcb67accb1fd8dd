# Run at build time (cmake -P): writes OUTPUT, a source defining the git commit and whether the
# tracked tree had changes, only when they changed (so nothing relinks on a rebuild without one).
execute_process(COMMAND git -C "${SOURCE_DIR}" rev-parse HEAD
                OUTPUT_VARIABLE commit RESULT_VARIABLE rc OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT rc EQUAL 0 OR commit STREQUAL "")
  set(commit "unknown")
endif()
execute_process(COMMAND git -C "${SOURCE_DIR}" status --porcelain --untracked-files=no
                OUTPUT_VARIABLE status RESULT_VARIABLE rc OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
set(dirty false)
if(rc EQUAL 0 AND NOT status STREQUAL "")
  set(dirty true)
endif()
set(text "// Generated at build time by cmake/GitInfo.cmake: do not edit.
#include \"sim/pipeline/build_info.hpp\"
namespace occloop::build_info {
const char* gitCommit() { return \"${commit}\"; }
bool gitDirty() { return ${dirty}; }
}  // namespace occloop::build_info
")
if(EXISTS "${OUTPUT}")
  file(READ "${OUTPUT}" old)
endif()
if(NOT old STREQUAL text)
  file(WRITE "${OUTPUT}" "${text}")
endif()
