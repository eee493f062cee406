# ctest -R function_size: at most 120 lines a function (from the line of its name to its closing
# brace) over eval/, sim/ and nn/executor.cc, the code that grew long functions before: a longer
# function is a step that wants its own name. The report lists each function over the limit
# with its file:line and length, and exits non-zero.
#
# The functions and their extents come from universal-ctags (Debian's universal-ctags), which
# reads the whole set in well under a second; clang-tidy's readability-function-size did the same
# job in 95-170 s of CI time, as it parses every file in full.
#   cmake -DCTAGS=ctags -DROOT=<source tree> [-DFILES=a.cc;b.cc] -P CheckFunctionSize.cmake
if(NOT CTAGS)
  message(FATAL_ERROR "universal-ctags not found; scripts/setup.sh installs it (apt: universal-ctags)")
endif()
set(_limit 120)
if(FILES)
  set(_sources ${FILES})
else()
  file(GLOB _sources ${ROOT}/eval/*.cc ${ROOT}/sim/*.cc)
  list(APPEND _sources ${ROOT}/nn/executor.cc)
endif()
list(SORT _sources)
list(LENGTH _sources _count)
execute_process(
  COMMAND ${CTAGS} --languages=C++ --kinds-C++=f --fields=+ne -x "--_xformat=%{end} %n %F:%n %N"
          ${_sources}
  WORKING_DIRECTORY ${ROOT}
  RESULT_VARIABLE _rc OUTPUT_VARIABLE _out ERROR_VARIABLE _err)
if(NOT _rc EQUAL 0)
  message(FATAL_ERROR "function_size: ctags failed (${_rc}): ${_err}")
endif()
string(REPLACE "\n" ";" _tags "${_out}")
set(_functions 0)
set(_long "")
foreach(_tag IN LISTS _tags)
  if(NOT _tag MATCHES "^([0-9]+) ([0-9]+) (.+)$")
    continue()
  endif()
  math(EXPR _lines "${CMAKE_MATCH_1} - ${CMAKE_MATCH_2} + 1")
  math(EXPR _functions "${_functions} + 1")
  if(_lines GREATER _limit)
    string(APPEND _long "  ${CMAKE_MATCH_3}: ${_lines} lines\n")
  endif()
endforeach()
if(_functions EQUAL 0)
  message(FATAL_ERROR "function_size: ctags found no function in ${_count} files")
endif()
if(_long)
  message(FATAL_ERROR "functions over ${_limit} lines (split each into named steps):\n${_long}")
endif()
message(STATUS "function_size: ${_functions} functions in ${_count} files, each within ${_limit} lines")
