#include "manifest/vocabulary.h"

#include <algorithm>

namespace rsim::manifest {
namespace {

bool In(const std::vector<std::string>& set, std::string_view value) {
  return std::find(set.begin(), set.end(), value) != set.end();
}

}  // namespace

EnumSet EmbodimentTags(const std::vector<std::string>& embodiments) {
  EnumSet set{"embodiment tag", embodiments};
  set.values.push_back("custom");
  set.values.push_back("any");
  // OpenRAL tags with no rsim scene: refused with a reason instead of a "did you mean".
  const std::string why =
      "OpenRAL knows this embodiment but rsim has no scene for it; use one of rsim's "
      "embodiments, or 'custom' with embodiment_extra and your own scene (rsim check --scene)";
  for (const char* tag : {"aloha_agilex", "g1", "gr1", "h1", "mobile_base", "openarm",
                          "panda_mobile", "rizon4", "so101_follower"}) {
    if (!In(embodiments, tag)) set.refuse[tag] = why;
  }
  return set;
}

const EnumSet& ControlModes() {
  static const EnumSet kSet{
      "control mode",
      {"joint_position", "joint_velocity", "joint_torque", "joint_trajectory", "cartesian_pose",
       "cartesian_delta", "cartesian_twist", "body_twist", "foot_placement", "gripper_binary",
       "gripper_position", "dex_hand_joint", "composite_mode"}};
  return kSet;
}

const EnumSet& SkillKinds() {
  static const EnumSet kSet{
      "skill kind",
      {"vla", "wam", "ros_action", "ros_service", "detector", "vlm", "reward", "playbook"}};
  return kSet;
}

const EnumSet& ModelFamilies() {
  static const EnumSet kSet{"model family",
                            {"smolvla", "pi05", "xvla", "act", "diffusion", "rldx", "molmoact2",
                             "gr00t", "diffuser_actor", "openvla"}};
  return kSet;
}

const EnumSet& LicensePostures() {
  static const EnumSet kSet{
      "license posture",
      {"apache-2.0", "mit", "bsd", "permissive_research", "nvidia_non_commercial",
       "nvidia_open_model", "rlwrld_non_commercial", "proprietary", "unknown"}};
  return kSet;
}

const EnumSet& Roles() {
  static const EnumSet kSet{"role", {"s0", "s1", "s2"}};
  return kSet;
}

const EnumSet& Runtimes() {
  static const EnumSet kSet{
      "runtime", {"pytorch", "onnx", "tensorrt", "trt_llm", "vllm", "gguf", "mlx", "jax"}};
  return kSet;
}

const EnumSet& QuantizationDtypes() {
  static const EnumSet kSet{"quantization dtype",
                            {"fp32", "fp16", "bf16", "int8", "int4", "fp4_nvfp4"}};
  return kSet;
}

const EnumSet& QuantizationBackends() {
  static const EnumSet kSet{"quantization backend", {"pytorch", "onnx", "tensorrt", "gguf", "mlx"}};
  return kSet;
}

const EnumSet& SensorModalities() {
  static const EnumSet kSet{
      "sensor modality",
      {"rgb", "depth", "stereo", "ir", "point_cloud", "lidar_2d", "imu", "force_torque",
       "joint_state", "tactile_vision", "tactile_array", "audio", "gps", "battery"}};
  return kSet;
}

const EnumSet& SkillActions() {
  static const EnumSet kSet{
      "action", {"pick",   "place", "pick_and_place", "transfer", "grasp",  "release", "open",
                 "close",  "push",  "pull",           "slide",    "insert", "pour",    "wipe",
                 "rotate", "reach", "look",           "navigate", "wave",   "shake",   "generalist",
                 "detect", "query", "monitor",        "plan"}};
  return kSet;
}

const EnumSet& GripperConventions() {
  static const EnumSet kSet{"gripper convention",
                            {"normalized_open_unit", "normalized_open_symmetric",
                             "binary_close_one", "raw_joint_rad", "width_meters"}};
  return kSet;
}

const EnumSet& ControlModeKinds() {
  static const EnumSet kSet{"control mode semantics", {"absolute", "delta"}};
  return kSet;
}

const EnumSet& ActionRepresentations() {
  static const EnumSet kSet{"action representation",
                            {"joint_positions", "joint_velocities", "delta_ee_6d_plus_gripper",
                             "delta_ee_6d", "delta_ee_3d_plus_gripper", "cartesian_pose"}};
  return kSet;
}

const EnumSet& StateLayouts() {
  static const EnumSet kSet{"state layout",
                            {"smolvla_9d", "human300_16d", "gr1", "rc365", "simpler_widowx",
                             "simpler_google", "libero_eef8d"}};
  return kSet;
}

const EnumSet& QuaternionConventions() {
  static const EnumSet kSet{"quaternion convention", {"xyzw", "wxyz"}};
  return kSet;
}

const EnumSet& CapabilityFlags() {
  static const EnumSet kSet{
      "capability flag",
      {"locomotion", "can_lift_kg", "has_dexterous_hands", "has_tactile", "has_force_control",
       "has_vision", "has_lidar", "has_vision_slam", "has_audio", "bimanual",
       "supported_control_modes", "supported_vla_embodiments", "embodiment_tags"}};
  return kSet;
}

const EnumSet& EmbodimentKinds() {
  static const EnumSet kSet{"embodiment kind",
                            {"humanoid", "manipulator", "bimanual", "quadruped", "mobile_base",
                             "mobile_manipulator", "drone", "planar_pusher"}};
  return kSet;
}

const EnumSet& JointTypes() {
  static const EnumSet kSet{"joint type",
                            {"revolute", "prismatic", "continuous", "fixed", "floating", "planar"}};
  return kSet;
}

const EnumSet& JointRoles() {
  static const EnumSet kSet{
      "joint role", {"arm", "base", "gripper", "torso", "leg", "head", "neck", "wheel", "unknown"}};
  return kSet;
}

const EnumSet& GoalBuilders() {
  static const EnumSet kSet{"goal builder", {"joint", "pose", "look_at"}};
  return kSet;
}

const std::vector<std::string>& ExternalBenchmarkNames() {
  static const std::vector<std::string> kValues = {"aloha",
                                                   "aloha_insertion",
                                                   "aloha_transfer_cube",
                                                   "gr1_tabletop",
                                                   "libero_10",
                                                   "libero_goal",
                                                   "libero_object",
                                                   "libero_spatial",
                                                   "maniskill3_panda",
                                                   "metaworld_mt10",
                                                   "metaworld_mt50",
                                                   "pusht",
                                                   "rlbench",
                                                   "robocasa_pnp",
                                                   "robotwin",
                                                   "simpler_env_widowx"};
  return kValues;
}

bool IsGripperMode(std::string_view mode) {
  return mode == "gripper_binary" || mode == "gripper_position";
}
bool IsCartesianMode(std::string_view mode) {
  return mode == "cartesian_pose" || mode == "cartesian_delta" || mode == "cartesian_twist";
}
bool IsJointMode(std::string_view mode) {
  return mode == "joint_position" || mode == "joint_velocity" || mode == "joint_torque";
}
bool IsActuatingKind(std::string_view kind) {
  return kind == "vla" || kind == "ros_action" || kind == "ros_service";
}
bool IsCommercialPosture(std::string_view license) {
  return In({"apache-2.0", "mit", "bsd", "nvidia_open_model"}, license);
}

}  // namespace rsim::manifest
