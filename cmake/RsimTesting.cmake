include(GoogleTest)

# rsim_add_test(<name> SRCS a_test.cc... LIBS rsim::manifest... [LABELS l...])
# Tests get absolute paths to the source tree, so they run from any working directory.
function(rsim_add_test name)
  cmake_parse_arguments(ARG "" "" "SRCS;LIBS;LABELS" ${ARGN})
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
  set(_labels unit ${ARG_LABELS})
  # The data for code that discovers it (Workspace::Discover): the source tree.
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60
                       PROPERTIES LABELS "${_labels}" TIMEOUT 120
                                  ENVIRONMENT "RSIM_ROOT=${PROJECT_SOURCE_DIR}")
endfunction()
