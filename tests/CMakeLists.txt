add_subdirectory(core)
add_subdirectory(manifest)
add_subdirectory(nn)
add_subdirectory(net)
add_subdirectory(sim)
add_subdirectory(policies)
add_subdirectory(embodiments)
add_subdirectory(eval)
if(RSIM_BUILD_BENCHMARKS)
  add_subdirectory(benchmark)
endif()

# Formatting is part of the suite: clang-format (Debian 12's, v14) over every C++ file.
find_program(CLANG_FORMAT_EXECUTABLE NAMES clang-format clang-format-14)
if(CLANG_FORMAT_EXECUTABLE)
  add_test(NAME clang_format
           COMMAND ${CMAKE_COMMAND} -DCLANG_FORMAT=${CLANG_FORMAT_EXECUTABLE}
                   -DROOT=${PROJECT_SOURCE_DIR} -P ${PROJECT_SOURCE_DIR}/cmake/CheckFormat.cmake)
  set_tests_properties(clang_format PROPERTIES LABELS "lint" TIMEOUT 120)
endif()

# Function size is part of the suite too: at most 120 lines a function over eval/, sim/ and
# nn/executor.cc, measured with universal-ctags (cmake/CheckFunctionSize.cmake). Without ctags
# the test fails saying so (scripts/setup.sh installs it). The second test proves the check
# bites: a generated 121-line function must be reported with its file:line and length.
find_program(CTAGS_EXECUTABLE NAMES ctags-universal ctags)
add_test(NAME function_size
         COMMAND ${CMAKE_COMMAND} -DCTAGS=${CTAGS_EXECUTABLE} -DROOT=${PROJECT_SOURCE_DIR}
                 -P ${PROJECT_SOURCE_DIR}/cmake/CheckFunctionSize.cmake)
set(_long_function "int Short() { return 1; }\n\nint TooLong(int x) {\n")
foreach(_i RANGE 1 118)
  string(APPEND _long_function "  x += ${_i};\n")
endforeach()
string(APPEND _long_function "  return x;\n}\n")
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/function_size_fixture/too_long.cc "${_long_function}")
add_test(NAME function_size_reports_a_long_function
         COMMAND ${CMAKE_COMMAND} -DCTAGS=${CTAGS_EXECUTABLE}
                 -DROOT=${CMAKE_CURRENT_BINARY_DIR}/function_size_fixture -DFILES=too_long.cc
                 -P ${PROJECT_SOURCE_DIR}/cmake/CheckFunctionSize.cmake)
set_tests_properties(function_size PROPERTIES LABELS "lint" TIMEOUT 60)
set_tests_properties(function_size_reports_a_long_function PROPERTIES
                     LABELS "lint" TIMEOUT 60
                     PASS_REGULAR_EXPRESSION "too_long.cc:3 TooLong: 121 lines")

# The relocatable install: installed, moved, run from / with an empty environment.
add_test(NAME relocatable_install
         COMMAND bash ${PROJECT_SOURCE_DIR}/tests/install/relocatable_install_test.sh
                 ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR})
set_tests_properties(relocatable_install PROPERTIES LABELS "unit" TIMEOUT 300)
