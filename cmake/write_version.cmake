# Writes the provenance header (src/version.hpp.in) with the source tree's commit, at every
# build: a hash taken when CMake configured would go stale with the next commit. "-dirty" marks
# uncommitted changes. configure_file leaves the header untouched when its text is unchanged, so
# nothing recompiles unless the commit moved.
# Arguments (-D): SOURCE_DIR, INPUT, OUTPUT, PROJECT_VERSION, GIT_EXECUTABLE (may be empty).
set(GRANWAVE_GIT_HASH "unknown")
if(GIT_EXECUTABLE AND EXISTS "${SOURCE_DIR}/.git")
  execute_process(COMMAND "${GIT_EXECUTABLE}" describe --always --dirty --abbrev=12 --exclude=*
                  WORKING_DIRECTORY "${SOURCE_DIR}"
                  OUTPUT_VARIABLE described OUTPUT_STRIP_TRAILING_WHITESPACE
                  RESULT_VARIABLE status ERROR_QUIET)
  if(status EQUAL 0 AND described)
    set(GRANWAVE_GIT_HASH "${described}")
  endif()
endif()
configure_file("${INPUT}" "${OUTPUT}" @ONLY)
