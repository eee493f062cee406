# rsim::policies — the Policy interface, built-in baselines and the privileged scripted experts
# (IK on the simulator state), and skills' ONNX exports. Depends on rsim::sim, rsim::nn and Eigen.
add_library(rsim_policies
  baselines.cc
  diffusion_sampler.cc
  fault_policies.cc
  onnx_policy.cc
  registry.cc
  scripted/aloha_experts.cc
  scripted/franka_panda_expert.cc
  scripted/google_robot_expert.cc
  scripted/ik.cc
  scripted/pusht_expert.cc
  scripted/sawyer_expert.cc
  scripted/so100_follower_expert.cc
  scripted/ur_expert.cc
  scripted/widowx_expert.cc
)
add_library(rsim::policies ALIAS rsim_policies)
rsim_target_defaults(rsim_policies)
target_link_libraries(rsim_policies PUBLIC rsim::sim rsim::nn Eigen3::Eigen)
