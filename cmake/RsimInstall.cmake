# A relocatable install: `cmake --install build --prefix P` gives P/bin/rsim, its data in
# P/share/rsim (embodiments, skills, suites, the ONNX conformance skip list) and MuJoCo's
# library in P/lib, found through an $ORIGIN-relative RPATH. Nothing refers to the source tree:
# rsim finds its data from where its executable is (eval/workspace.h); install with --strip so
# the debug information's source paths do not travel either.
include(GNUInstallDirs)
set_target_properties(rsim PROPERTIES INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
install(TARGETS rsim RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
get_target_property(_mujoco_library mujoco::mujoco IMPORTED_LOCATION)
if(_mujoco_library)
  # The SDK's libmujoco.so.X.Y.Z and the soname link the binary asks for.
  file(GLOB _mujoco_files "${_mujoco_library}*" "${RSIM_MUJOCO_DIR}/lib/libmujoco.so*")
  install(FILES ${_mujoco_files} DESTINATION ${CMAKE_INSTALL_LIBDIR})
endif()
set(_share ${CMAKE_INSTALL_DATADIR}/rsim)
# Embodiments: their data, not their C++ (compiled into the binary).
install(DIRECTORY embodiments/ DESTINATION ${_share}/embodiments
        FILES_MATCHING PATTERN "*.xml" PATTERN "*.yaml" PATTERN "*.md" PATTERN "*.png"
                       PATTERN "*.stl" PATTERN "*.obj" PATTERN "*.sha256")
# gym-aloha's scenes as its wheel ships them (scripts/fetch_gym_aloha.sh): the reference tasks
# name them at ../../../.deps/ from their task.yaml, so they go to share/rsim/.deps/ as they are.
file(STRINGS ${PROJECT_SOURCE_DIR}/scripts/gym-aloha-version.txt _gym_aloha_pin LIMIT_COUNT 1)
string(REGEX MATCH "^[^ ]+" _gym_aloha_version "${_gym_aloha_pin}")
install(DIRECTORY ${PROJECT_SOURCE_DIR}/.deps/gym_aloha-${_gym_aloha_version}/
        DESTINATION ${_share}/.deps/gym_aloha-${_gym_aloha_version} OPTIONAL)
install(DIRECTORY rskills/ DESTINATION ${_share}/rskills)
install(DIRECTORY eval/suites/ DESTINATION ${_share}/eval/suites)
install(FILES nn/conformance_skips.txt DESTINATION ${_share}/nn)
