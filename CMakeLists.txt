cmake_minimum_required(VERSION 3.25)
# RelWithDebInfo with line tables and function names (-g1), not full debug information: it
# compiles the heavy translation units (nlohmann-json, CLI11, gtest) 25-35 % faster, and
# backtraces and sanitizer reports still name file:line. A cache entry set on the command line
# wins; use CMAKE_BUILD_TYPE=Debug for variables in a debugger.
# Cache entries, not the *_INIT variables: CMake appends its own "-O2 -g -DNDEBUG" to an _INIT
# value, and the later -g then wins on the compiler's command line.
set(CMAKE_C_FLAGS_RELWITHDEBINFO "-O2 -g1 -DNDEBUG" CACHE STRING "C flags of RelWithDebInfo builds")
set(CMAKE_CXX_FLAGS_RELWITHDEBINFO "-O2 -g1 -DNDEBUG" CACHE STRING
    "C++ flags of RelWithDebInfo builds")
project(rsim VERSION 0.1.0 LANGUAGES C CXX)

# Options (see README "Building").
option(RSIM_BUILD_TESTS "Build the gtest suite" ON)
option(RSIM_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)
option(RSIM_WERROR "Treat compiler warnings as errors (on in CI and the set-up script)" OFF)
set(RSIM_SANITIZE "" CACHE STRING "Sanitizers to build with: '', 'address;undefined' or 'thread'")
option(RSIM_FUZZ "Build the libFuzzer targets in tests/fuzz (clang; implies ASan+UBSan)" OFF)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

list(APPEND CMAKE_MODULE_PATH "${PROJECT_SOURCE_DIR}/cmake")
include(RsimFuzz)
include(RsimOptions)
include(RsimDependencies)

# Layers, in dependency order: each folder is one library and may only use the ones above it.
add_subdirectory(core)
add_subdirectory(manifest)
add_subdirectory(nn)
add_subdirectory(net)
add_subdirectory(sim)
add_subdirectory(policies)
add_subdirectory(embodiments)
add_subdirectory(eval)

# rsim's data beside its binary (eval/workspace.h finds <bin>/../share/rsim): the build tree's
# share/rsim links the source folders, `cmake --install` copies them (cmake/RsimInstall.cmake).
set(RSIM_BUILD_DATA ${CMAKE_BINARY_DIR}/share/rsim)
file(MAKE_DIRECTORY ${RSIM_BUILD_DATA}/eval ${RSIM_BUILD_DATA}/nn)
# .deps: the reference tasks' scenes (gym-aloha's), named from task.yaml at ../../../.deps/.
foreach(_data embodiments rskills results eval/suites nn/conformance_skips.txt .deps)
  file(CREATE_LINK ${PROJECT_SOURCE_DIR}/${_data} ${RSIM_BUILD_DATA}/${_data} SYMBOLIC)
endforeach()
include(RsimInstall)

if(RSIM_BUILD_TESTS)
  enable_testing()
  include(RsimTesting)
  add_subdirectory(tests)
endif()
if(RSIM_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
