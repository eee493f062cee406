#pragma once

// rsim's robot file (scenes/<embodiment>/robot.yaml): the robot's joints, cameras and action
// surface as MuJoCo actuator groups. The compatibility checker matches a manifest against this
// description, and sim/ verifies the description against the compiled MJCF.

#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "manifest/yaml_document.h"

namespace rsim::manifest {

struct JointDescription {
  std::string name;
  std::optional<std::string> mjcf_joint;     // default: name
  std::string type;                          // JointTypes()
  std::string role = "unknown";              // JointRoles()
  std::optional<std::vector<double>> range;  // [lo, hi] in rad or m

  const std::string& mjcf_name() const { return mjcf_joint ? *mjcf_joint : name; }
};

struct CameraDescription {
  std::string name;
  std::optional<std::string> mjcf_camera;  // default: name
  std::int64_t width = 0;
  std::int64_t height = 0;
  double fps = 0;
  std::string modality = "rgb";
  std::string vla_feature_key;

  const std::string& mjcf_name() const { return mjcf_camera ? *mjcf_camera : name; }
};

// Which MJCF actuator a DoF drives: by name (rsim's own scenes), or, for MJCF as others write it
// (gym-aloha's actuators have no names), by the joint it drives or by its index in the compiled
// model. Exactly one is set. ResolveActuator (manifest/compatibility.h) finds it in a scene.
struct ActuatorRef {
  std::string name;                   // the MJCF actuator's name
  std::optional<std::string> joint;   // the MJCF joint it drives (joint transmission)
  std::optional<std::int64_t> index;  // its index in the compiled model, 0-based

  // "actuator left/waist", "the actuator driving joint 'vx300s_left/waist'", "actuator #6".
  std::string Describe() const;
  bool operator==(const ActuatorRef&) const = default;
};

// One degree of freedom of an action group: ctrl = scale * action + offset on `actuator`.
struct ActionDof {
  std::string joint;     // a JointDescription name
  ActuatorRef actuator;  // written as a name, {joint: J} or {index: N}
  double scale = 1.0;
  double offset = 0.0;
  std::optional<std::string> gripper_convention;  // set on gripper DoFs
  // A second actuator driven with the negated ctrl: a gripper whose two fingers have their own
  // actuators, driven with +g and -g (gym-aloha's ViperX).
  std::optional<ActuatorRef> mirrored_by;
};

// How a cartesian group (cartesian_delta, cartesian_pose) reaches the actuators: rsim's arms have
// position servos, so a controller between the policy and the servos turns each end-effector
// command into joint targets of a joint_position group. It is part of the group's declared
// semantics; `rsim check` prints it (DescribeController).
struct CartesianController {
  // "differential_ik": damped least squares on the site's Jacobian, iterated from the measured
  // joints towards the commanded pose, with a null-space pull to a posture, each joint's step
  // bounded per control step and its target clamped to the joint's range.
  // "mocap_weld": the command moves a mocap body that a weld equality ties to the hand, as
  // Meta-World drives its Sawyer: mocap_pos += clip(action) * position_scale (in float32 for a
  // float32 group), mocap_quat = `mocap_quat` every step; no joints, position only.
  std::string type = "differential_ik";
  std::int64_t drives_group = 0;          // differential_ik: the joint_position group it drives
  std::optional<std::string> mocap_body;  // mocap_weld: the mocap body
  std::optional<std::vector<double>> mocap_quat;  // mocap_weld: written every step (w x y z)
  std::string site;                               // the MJCF site whose pose is commanded
  // Frame of positions and rotations: "base" (the MJCF body `frame_body`), "world", or "ee" (the
  // site itself; deltas only).
  std::string frame;
  std::optional<std::string> frame_body;
  // The rotation part of an action. Deltas: "axis_angle" or "rpy" (3 numbers) or "none"
  // (position only). Poses: "quaternion" (w x y z), "axis_angle", "rot6d" (the first two columns
  // of the rotation matrix) or "none".
  std::string rotation;
  double position_scale = 1.0;        // metres per action unit
  double rotation_scale = 1.0;        // radians per action unit
  std::optional<double> action_clip;  // each action value is clipped to +-this first
  double damping = 0.05;              // lambda in J^T (J J^T + lambda^2 I)^-1
  double rotation_weight = 0.3;       // metres per radian where position and rotation mix
  std::int64_t iterations = 5;        // DLS iterations per control step
  double max_joint_step = 0.2;        // rad (or m) per joint per control step
  double nullspace_gain = 0.0;        // pull toward the posture, per iteration
  // The posture the null-space pull aims at, one value per driven joint; default the model's
  // qpos0.
  std::optional<std::vector<double>> posture;
  // ctrl = target + qfrc_bias / kp: cancels a position servo's steady droop under gravity.
  bool gravity_feedforward = false;
  std::string convention;  // where the convention comes from, in words ("LIBERO's OSC_POSE ...")

  // Action numbers this controller reads: 3 for position plus the rotation's.
  std::int64_t ActionDim() const;
};

struct ActionGroup {
  std::int64_t group = 0;  // MJCF actuator group, 0-5
  std::string control_mode;
  std::string vla_action_key;
  std::int64_t n_dof = 0;
  std::vector<ActionDof> dofs;  // in action order; empty for a cartesian group
  // Set exactly on cartesian groups: they have no actuators of their own.
  std::optional<CartesianController> controller;
  // "float64": ctrl = scale * action + offset in double. "float32": the action rounded to float32
  // and the affine map computed in float32, as NumPy 2 computes it for a float32 action
  // (gym-aloha's gripper unnormalisation).
  std::string arithmetic = "float64";

  std::vector<std::string> joint_order() const;  // the dofs' joints (none for a cartesian group)
};

struct StateDescription {
  std::string vla_feature_key = "observation.state";
  std::int64_t group = 0;  // state = this group's joints, in its action units
};

struct RobotDescription {
  std::string schema_version = "0.1";
  std::string name;
  std::string description;
  std::string embodiment_kind;
  std::vector<std::string> embodiment_tags;
  std::string mjcf;  // path relative to the robot file's folder
  // "mjcf": each action group is the MJCF actuators of that group number (rsim's own scenes).
  // "robot_file": the groups are the actuators this file lists, whatever their MJCF group (a
  // reference scene whose actuators carry none).
  std::string actuator_groups = "mjcf";
  std::vector<JointDescription> joints;
  std::vector<CameraDescription> cameras;
  std::vector<ActionGroup> action_groups;
  std::optional<StateDescription> state;
  std::map<std::string, nlohmann::json> capabilities;

  const JointDescription* FindJoint(std::string_view name) const;
  const CameraDescription* FindCamera(std::string_view name) const;
  const ActionGroup* FindGroup(std::int64_t group) const;
  // The joints `group` moves: its own dofs', or its controller's driven group's.
  std::vector<std::string> MovedJoints(const ActionGroup& group) const;
};

// A cartesian group's controller in words, for the checker's report ("differential IK at site
// grip_site onto group 1's 7 joints, frame base (link0), ..."); "" for other groups.
std::string DescribeController(const ActionGroup& group, const RobotDescription& robot);

struct LoadedRobot {
  RobotDescription robot;
  std::filesystem::path file;
  std::filesystem::path mjcf_path;  // resolved, inside the robot's folder
};

// Throws rsim::InputError listing every problem (unknown keys included: the reference drops
// them silently).
LoadedRobot LoadRobot(const std::filesystem::path& file);
LoadedRobot ParseRobot(const YamlDocument& document);

nlohmann::json RobotJsonSchema();

}  // namespace rsim::manifest
