# Writes OUT with the source tree's current git commit, and only when it changed, so that the
# build after a commit recompiles eval/build_info.cc alone. eval/CMakeLists.txt runs it at every
# build: a revision read once at configure time went stale with the first commit after it, and
# results recorded their provenance from it.
execute_process(COMMAND git -C "${SOURCE_DIR}" rev-parse --short=12 HEAD
                OUTPUT_VARIABLE _revision OUTPUT_STRIP_TRAILING_WHITESPACE
                RESULT_VARIABLE _rc ERROR_QUIET)
if(NOT _rc EQUAL 0 OR NOT _revision)
  set(_revision "unknown")
endif()
set(_text "// Written by cmake/GitRevision.cmake at build time.\n#define RSIM_GIT_REVISION \"${_revision}\"\n")
set(_old "")
if(EXISTS "${OUT}")
  file(READ "${OUT}" _old)
endif()
if(NOT _old STREQUAL _text)
  file(WRITE "${OUT}" "${_text}")
endif()
