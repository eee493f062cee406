# rsim::policies — the Policy interface, built-in baselines and fault policies, skills' ONNX
# exports, policies served over openpi's WebSocket protocol (remote_policy), and the skeleton scripted experts stand on (scripted/: privileged state, arms bound to
# the action, IK, waypoint trajectories). The experts themselves live with their embodiments
# (embodiments/). Depends on rsim::sim, rsim::nn and Eigen.
add_library(rsim_policies
  baselines.cc
  diffusion_sampler.cc
  fault_policies.cc
  onnx_policy.cc
  remote_policy.cc
  registry.cc
  scripted/expert.cc
  scripted/ik.cc
  scripted/trajectory.cc
)
add_library(rsim::policies ALIAS rsim_policies)
rsim_target_defaults(rsim_policies)
target_link_libraries(rsim_policies PUBLIC rsim::sim rsim::nn rsim::net Eigen3::Eigen)
# openpi's resize-with-pad for served policies' images.
target_link_libraries(rsim_policies PRIVATE opencv_imgproc)
target_include_directories(rsim_policies SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
