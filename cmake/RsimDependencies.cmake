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

# MuJoCo 3.x: an installed package if CMake finds one (mujoco_DIR), else the C SDK that
# scripts/fetch_mujoco.sh unpacks from the pinned PyPI wheel into .deps/.
file(STRINGS "${PROJECT_SOURCE_DIR}/scripts/mujoco-version.txt" RSIM_MUJOCO_VERSION LIMIT_COUNT 1)
set(RSIM_MUJOCO_DIR "${PROJECT_SOURCE_DIR}/.deps/mujoco-${RSIM_MUJOCO_VERSION}" CACHE PATH
    "MuJoCo C SDK folder (include/, lib/) used when no installed MuJoCo package is found")
find_package(mujoco 3 QUIET CONFIG)
if(NOT TARGET mujoco::mujoco)
  find_path(MUJOCO_INCLUDE_DIR mujoco/mujoco.h PATHS "${RSIM_MUJOCO_DIR}/include" NO_DEFAULT_PATH)
  find_library(MUJOCO_LIBRARY NAMES mujoco PATHS "${RSIM_MUJOCO_DIR}/lib" NO_DEFAULT_PATH)
  if(NOT MUJOCO_INCLUDE_DIR OR NOT MUJOCO_LIBRARY)
    message(FATAL_ERROR "MuJoCo 3.x not found: run scripts/fetch_mujoco.sh (or scripts/setup.sh), "
                        "or point mujoco_DIR at an installed MuJoCo 3.x")
  endif()
  add_library(mujoco::mujoco SHARED IMPORTED)
  set_target_properties(mujoco::mujoco PROPERTIES
    IMPORTED_LOCATION "${MUJOCO_LIBRARY}"
    INTERFACE_INCLUDE_DIRECTORIES "${MUJOCO_INCLUDE_DIR}")
  message(STATUS "MuJoCo SDK: ${MUJOCO_LIBRARY}")
endif()
# Binaries find libmujoco through their RPATH (build tree) wherever they run from.
set(CMAKE_BUILD_RPATH_USE_ORIGIN OFF)

# Headless rendering: EGL (Mesa's surfaceless llvmpipe, or an NVIDIA device) and desktop GL.
find_package(OpenGL REQUIRED COMPONENTS EGL OpenGL)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
# sha256 of scene, suite and weight files in results' provenance.
find_package(OpenSSL 3 REQUIRED COMPONENTS Crypto)
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs videoio)
# `rsim collect` writes demonstrations as HDF5 episodes (the layout the ACT codebase reads).
find_package(HDF5 1.10 REQUIRED COMPONENTS C)
# Served policies (net/): WebSocket on Boost.Beast (header-only in Boost 1.74), MessagePack on
# msgpack-cxx (its config is installed as msgpack, in cmake/msgpackc-cxx/).
find_package(Boost 1.74 REQUIRED)
find_package(Threads REQUIRED)
find_package(msgpack 4 REQUIRED CONFIG)
# rsim's own ONNX executor (nn/): models parsed with the ONNX project's library and protobuf.
find_package(Protobuf 3 REQUIRED)
find_package(ONNX 1.12 REQUIRED CONFIG)
