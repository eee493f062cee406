# rsim::sim — MuJoCo ownership, scene loading confined to the scene folder, the scene surface,
# the MuJoCo error bridge, EGL contexts and the offscreen renderer, action maps, and what tasks
# are (task.yaml, the Task interface, the SceneTask base), cartesian controllers. The tasks live with their
# embodiments (embodiments/). Depends on rsim::manifest and MuJoCo.
add_library(rsim_sim
  action_map.cc
  cartesian_controller.cc
  egl_context.cc
  mujoco_errors.cc
  physics_fingerprint.cc
  renderer.cc
  scene.cc
  scene_task.cc
  task.cc
)
# A float32 action group maps as NumPy does: product and sum rounded apart, on any -march.
set_source_files_properties(action_map.cc PROPERTIES COMPILE_OPTIONS -ffp-contract=off)
add_library(rsim::sim ALIAS rsim_sim)
rsim_target_defaults(rsim_sim)
target_link_libraries(rsim_sim PUBLIC rsim::manifest mujoco::mujoco Eigen3::Eigen)
target_link_libraries(rsim_sim PRIVATE OpenGL::EGL OpenGL::OpenGL ${CMAKE_DL_LIBS})
