# rsim::embodiments — one folder per embodiment: its scene data (robot.xml, robot.yaml, NOTES.md,
# <task>/scene.xml and task.yaml), its tasks (<task>_task.cc) and scripted experts
# (<task>_expert.cc). The registry table is generated from the folders
# (cmake/RsimEmbodiments.cmake). Depends on rsim::sim and rsim::policies.
include(RsimEmbodiments)
rsim_embodiment_folders(RSIM_EMBODIMENTS ${CMAKE_CURRENT_SOURCE_DIR})
set(_table ${CMAKE_CURRENT_BINARY_DIR}/generated/builtin_table.cc)
rsim_embodiment_table(${_table} FUNCTION Builtin PREFIX RSIM_EMBODIMENTS)
add_library(rsim_embodiments registry.cc ${RSIM_EMBODIMENTS_SOURCES} ${_table})
add_library(rsim::embodiments ALIAS rsim_embodiments)
rsim_target_defaults(rsim_embodiments)
target_link_libraries(rsim_embodiments PUBLIC rsim::sim rsim::policies)
