include(GoogleTest)

# rsim_add_test(<name> SRCS a_test.cc... LIBS rsim::manifest... [LABELS l...] [TIMEOUT s])
# Tests get absolute paths to the source tree, so they run from any working directory.
function(rsim_add_test name)
  cmake_parse_arguments(ARG "" "TIMEOUT" "SRCS;LIBS;LABELS" ${ARGN})
  if(NOT ARG_TIMEOUT)
    set(ARG_TIMEOUT 120)
  endif()
  add_executable(${name} ${ARG_SRCS})
  rsim_target_defaults(${name})
  # Test code itself is compiled at -O1: its heavy translation units (gtest, gmock, nlohmann-json
  # templates) build about 30 % faster than at -O2, and what it tests, the libraries, stays at
  # the build type's level. Floating-point results do not depend on it (no -ffast-math, ISO
  # C++ mode: no contraction).
  target_compile_options(${name} PRIVATE $<$<CONFIG:RelWithDebInfo,Release>:-O1>)
  target_link_libraries(${name} PRIVATE GTest::gmock GTest::gtest_main ${ARG_LIBS})
  target_compile_definitions(${name} PRIVATE RSIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                             RSIM_TESTDATA_DIR="${PROJECT_SOURCE_DIR}/tests/testdata")
  # The data for code that discovers it (Workspace::Discover): the source tree.
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60
                       PROPERTIES LABELS unit TIMEOUT ${ARG_TIMEOUT}
                                  ENVIRONMENT "RSIM_ROOT=${PROJECT_SOURCE_DIR}")
  # More labels, set by a ctest include file that runs after the discovered list: PROPERTIES is
  # a flat key-value list that gtest_discover_tests re-splits, so a "unit;slurm" value there would
  # end the labels at "unit" and shift every later key (TIMEOUT, ENVIRONMENT) by one.
  if(ARG_LABELS)
    set(_labels_file ${CMAKE_CURRENT_BINARY_DIR}/${name}_labels.cmake)
    list(JOIN ARG_LABELS ";" _more)
    file(WRITE ${_labels_file}
         "if(${name}_TESTS)\n"
         "  set_tests_properties(\${${name}_TESTS} PROPERTIES LABELS \"unit;${_more}\")\n"
         "endif()\n")
    set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES ${_labels_file})
  endif()
endfunction()
