add_subdirectory(core)
add_subdirectory(manifest)
add_subdirectory(nn)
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

# Function size is part of the suite too: clang-tidy (Debian 12's, v14) over eval/, sim/ and
# nn/executor.cc, at most 120 lines a function.
# Without clang-tidy the test fails saying so (scripts/setup.sh installs it).
find_program(CLANG_TIDY_EXECUTABLE NAMES clang-tidy-14 clang-tidy)
add_test(NAME function_size
         COMMAND ${CMAKE_COMMAND} -DCLANG_TIDY=${CLANG_TIDY_EXECUTABLE}
                 -DROOT=${PROJECT_SOURCE_DIR} -DBUILD=${PROJECT_BINARY_DIR} -DJOBS=2
                 -P ${PROJECT_SOURCE_DIR}/cmake/CheckFunctionSize.cmake)
set_tests_properties(function_size PROPERTIES LABELS "lint" TIMEOUT 600)

# The relocatable install: installed, moved, run from / with an empty environment.
add_test(NAME relocatable_install
         COMMAND bash ${PROJECT_SOURCE_DIR}/tests/install/relocatable_install_test.sh
                 ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR})
set_tests_properties(relocatable_install PROPERTIES LABELS "unit" TIMEOUT 300)
