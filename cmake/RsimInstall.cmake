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
                       PATTERN "*.stl" PATTERN "*.obj" PATTERN "*.sha256"
                       REGEX "metaworld_ledger/[^/]*[.]json$")
# gym-aloha's and Meta-World's scenes as their wheels ship them (scripts/fetch_gym_aloha.sh,
# scripts/fetch_metaworld.sh): the reference tasks name them at ../../../.deps/ from their
# task.yaml, so they go to share/rsim/.deps/ as they are.
foreach(_reference gym_aloha:gym-aloha metaworld:metaworld)
  string(REPLACE ":" ";" _parts ${_reference})
  list(GET _parts 0 _folder)
  list(GET _parts 1 _pin_file)
  file(STRINGS ${PROJECT_SOURCE_DIR}/scripts/${_pin_file}-version.txt _pin LIMIT_COUNT 1)
  string(REGEX MATCH "^[^ ]+" _version "${_pin}")
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/.deps/${_folder}-${_version}/
          DESTINATION ${_share}/.deps/${_folder}-${_version} OPTIONAL)
endforeach()
install(DIRECTORY rskills/ DESTINATION ${_share}/rskills)
install(DIRECTORY eval/suites/ DESTINATION ${_share}/eval/suites)
install(FILES nn/conformance_skips.txt DESTINATION ${_share}/nn)
