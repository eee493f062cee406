# rsim::policies — the Policy interface, built-in baselines and fault policies, skills' ONNX
# exports, and the skeleton scripted experts stand on (scripted/: privileged state, arms bound to
# the action, IK, waypoint trajectories). The experts themselves live with their embodiments
# (embodiments/). Depends on rsim::sim, rsim::nn and Eigen.
add_library(rsim_policies
  baselines.cc
  diffusion_sampler.cc
  fault_policies.cc
  onnx_policy.cc
  registry.cc
  scripted/expert.cc
  scripted/ik.cc
  scripted/trajectory.cc
)
add_library(rsim::policies ALIAS rsim_policies)
rsim_target_defaults(rsim_policies)
target_link_libraries(rsim_policies PUBLIC rsim::sim rsim::nn Eigen3::Eigen)
