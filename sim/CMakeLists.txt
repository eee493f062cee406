# rsim::sim — MuJoCo ownership, scene loading, the scene surface, the MuJoCo error bridge (later:
# EGL rendering, observations, actions, tasks). Depends on rsim::manifest and MuJoCo.
add_library(rsim_sim
  mujoco_errors.cc
  scene.cc
)
add_library(rsim::sim ALIAS rsim_sim)
rsim_target_defaults(rsim_sim)
target_link_libraries(rsim_sim PUBLIC rsim::manifest mujoco::mujoco)
