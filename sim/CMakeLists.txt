# rsim::sim — MuJoCo ownership, scene loading, the scene surface, the MuJoCo error bridge (later:
# EGL rendering, observations, actions, tasks). Depends on rsim::manifest and MuJoCo.
add_library(rsim_sim
  action_map.cc
  egl_context.cc
  mujoco_errors.cc
  renderer.cc
  scene.cc
  task.cc
  task_registry.cc
  tasks/task_util.cc
  tasks/aloha/aloha_tasks.cc
)
add_library(rsim::sim ALIAS rsim_sim)
rsim_target_defaults(rsim_sim)
target_link_libraries(rsim_sim PUBLIC rsim::manifest mujoco::mujoco)
target_link_libraries(rsim_sim PRIVATE OpenGL::EGL OpenGL::OpenGL)
