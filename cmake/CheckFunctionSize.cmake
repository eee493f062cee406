# ctest -R function_size: clang-tidy's readability-function-size (at most 120 lines a function,
# the rule in .clang-tidy) over eval/, sim/ and nn/executor.cc, the code that grew long
# functions before. The report lists each function over the limit with its length.
# Needs the build's compile_commands.json (CMAKE_EXPORT_COMPILE_COMMANDS) and its generated
# headers, so it runs after the build, as a test. Files are checked JOBS at a time.
if(NOT CLANG_TIDY)
  message(FATAL_ERROR "clang-tidy-14 not found; scripts/setup.sh installs it (apt: clang-tidy-14)")
endif()
file(GLOB _sources ${ROOT}/eval/*.cc ${ROOT}/sim/*.cc)
list(APPEND _sources ${ROOT}/nn/executor.cc)
list(SORT _sources)
list(LENGTH _sources _count)
string(REPLACE ";" "\n" _lines "${_sources}")
set(_list ${BUILD}/function_size_files.txt)
file(WRITE ${_list} "${_lines}\n")
execute_process(
  COMMAND xargs -P ${JOBS} -n 4 ${CLANG_TIDY} -p ${BUILD} --quiet
  INPUT_FILE ${_list}
  RESULT_VARIABLE _rc OUTPUT_VARIABLE _out ERROR_VARIABLE _err)
if(NOT _rc EQUAL 0)
  message(FATAL_ERROR "functions over 120 lines (readability-function-size):\n${_out}\n${_err}")
endif()
message(STATUS "function_size: ${_count} files, every function within 120 lines")
