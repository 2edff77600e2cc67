# Writes rearrange/core/version.hpp with the git commit of the tree being built, at every build
# (a target of CMakeLists.txt runs this script): `git rev-parse --short HEAD`, with "-dirty" when
# tracked files differ from it, so that a binary built from uncommitted changes never names a
# commit it was not built from. configure_file() rewrites the header only when its text changes.
# Arguments: SOURCE_DIR, BINARY_DIR, GIT_EXECUTABLE (may be empty), PROJECT_VERSION.
set(REARRANGE_GIT_COMMIT "unknown")
if(GIT_EXECUTABLE AND EXISTS "${SOURCE_DIR}/.git")
  execute_process(COMMAND "${GIT_EXECUTABLE}" rev-parse --short HEAD
    WORKING_DIRECTORY "${SOURCE_DIR}" RESULT_VARIABLE _result
    OUTPUT_VARIABLE _commit OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
  if(_result EQUAL 0 AND _commit)
    set(REARRANGE_GIT_COMMIT "${_commit}")
    execute_process(COMMAND "${GIT_EXECUTABLE}" status --porcelain --untracked-files=no
      WORKING_DIRECTORY "${SOURCE_DIR}" OUTPUT_VARIABLE _changes ERROR_QUIET)
    if(_changes)
      string(APPEND REARRANGE_GIT_COMMIT "-dirty")
    endif()
  endif()
endif()
configure_file("${SOURCE_DIR}/cmake/version.hpp.in"
  "${BINARY_DIR}/include/rearrange/core/version.hpp" @ONLY)
