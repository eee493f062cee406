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
  tasks/pusht/coverage.cc
  tasks/pusht/pusht_tasks.cc
  tasks/franka_panda/franka_panda_tasks.cc
  tasks/google_robot/google_robot_tasks.cc
  tasks/sawyer/sawyer_tasks.cc
  tasks/ur/ur_tasks.cc
  tasks/so100_follower/so100_follower_tasks.cc
  tasks/widowx/widowx_tasks.cc
)
add_library(rsim::sim ALIAS rsim_sim)
rsim_target_defaults(rsim_sim)
target_link_libraries(rsim_sim PUBLIC rsim::manifest mujoco::mujoco)
target_link_libraries(rsim_sim PRIVATE OpenGL::EGL OpenGL::OpenGL ${CMAKE_DL_LIBS})
