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
