# rsim::policies — the Policy interface, built-in baselines and the privileged scripted experts
# (IK on the simulator state). Depends on rsim::sim and Eigen.
add_library(rsim_policies
  baselines.cc
  registry.cc
  scripted/aloha_experts.cc
  scripted/ik.cc
)
add_library(rsim::policies ALIAS rsim_policies)
rsim_target_defaults(rsim_policies)
target_link_libraries(rsim_policies PUBLIC rsim::sim Eigen3::Eigen)
