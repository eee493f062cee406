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

// One degree of freedom of an action group: ctrl = scale * action + offset on `actuator`.
struct ActionDof {
  std::string joint;     // a JointDescription name
  std::string actuator;  // the MJCF actuator name
  double scale = 1.0;
  double offset = 0.0;
  std::optional<std::string> gripper_convention;  // set on gripper DoFs
};

struct ActionGroup {
  std::int64_t group = 0;  // MJCF actuator group, 0-5
  std::string control_mode;
  std::string vla_action_key;
  std::int64_t n_dof = 0;
  std::vector<ActionDof> dofs;  // in action order

  std::vector<std::string> joint_order() const;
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
  std::vector<JointDescription> joints;
  std::vector<CameraDescription> cameras;
  std::vector<ActionGroup> action_groups;
  std::optional<StateDescription> state;
  std::map<std::string, nlohmann::json> capabilities;

  const JointDescription* FindJoint(std::string_view name) const;
  const CameraDescription* FindCamera(std::string_view name) const;
  const ActionGroup* FindGroup(std::int64_t group) const;
};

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
