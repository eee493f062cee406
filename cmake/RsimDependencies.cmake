# Third-party dependencies, all installed by name from the registries by scripts/setup.sh:
# Debian 12 packages (yaml-cpp, nlohmann-json, CLI11, GoogleTest, Google Benchmark).
find_package(yaml-cpp 0.7 REQUIRED)
find_package(nlohmann_json 3.11 REQUIRED)
find_package(CLI11 2.1 REQUIRED)
if(RSIM_BUILD_TESTS)
  find_package(GTest 1.12 REQUIRED)
endif()
if(RSIM_BUILD_BENCHMARKS)
  find_package(benchmark 1.7 REQUIRED)
endif()

# yaml-cpp 0.7's exported target is named `yaml-cpp`; give it a namespaced alias.
if(TARGET yaml-cpp AND NOT TARGET yaml-cpp::yaml-cpp)
  add_library(yaml-cpp::yaml-cpp ALIAS yaml-cpp)
endif()
