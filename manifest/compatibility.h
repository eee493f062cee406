#pragma once

// Can this skill run on this robot? The checker matches a manifest's sensors_required onto the
// robot's cameras and its actuators_required onto the robot's MuJoCo actuator groups, after
// verifying the robot file against the compiled scene. It works on plain data (SceneSurface),
// which sim/ extracts from an mjModel, so it has no MuJoCo dependency and is testable alone.
// Every check is reported, passed or failed, and every mismatch of a manifest at once.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "manifest/manifest.h"
#include "manifest/robot_description.h"

namespace rsim::manifest {

// What the compiled MuJoCo scene offers, read off the mjModel.
struct SceneActuator {
  std::string name;
  int group = 0;
  // "position" (gain fixed, affine bias -kp on length), "velocity" (affine bias on velocity
  // only), "motor" (no bias), or "other".
  std::string servo;
  // "joint", "tendon", "site", "body", "slidercrank" or "jointinparent".
  std::string transmission;
  std::string target;  // the joint, tendon, site or body it acts on
  bool ctrl_limited = false;
  double ctrl_min = 0;
  double ctrl_max = 0;
};

struct SceneCamera {
  std::string name;
  double fovy_deg = 0;
};

struct SceneSurface {
  std::string source;  // the scene file, for messages
  std::vector<std::string> joints;
  std::vector<SceneActuator> actuators;
  std::vector<SceneCamera> cameras;
  std::vector<std::string> sensors;
  std::vector<std::string> sites;      // a cartesian controller's site
  std::vector<std::string> bodies;     // its base frame
  std::vector<std::string> keyframes;  // its posture
  int offscreen_width = 0;             // the model's offscreen buffer: the largest renderable image
  int offscreen_height = 0;
};

// The control modes a MuJoCo actuator can serve: position servo -> joint_position,
// gripper_position; velocity servo -> joint_velocity; motor -> joint_torque; site or body
// transmission -> cartesian_*.
std::vector<std::string> ModesServedBy(const SceneActuator& actuator);

struct Check {
  std::string subject;  // "robot", "embodiment", "sensor observation.images.top", "actuator[0]" ...
  std::string what;     // the rule checked
  bool passed = false;
  std::string expected;
  std::string found;
};

// One manifest actuator bound to one robot action group.
struct ActuatorBinding {
  std::size_t requirement = 0;  // index into actuators_required
  std::int64_t group = 0;
  std::int64_t n_dof = 0;
  std::string vla_action_key;
  std::int64_t offset = 0;  // first index of this group's slice of the full action
  std::string controller;   // a cartesian group's controller (DescribeController), or ""
};

struct SensorBinding {
  std::size_t requirement = 0;
  std::string camera;  // the robot camera name
  std::string vla_feature_key;
  std::int64_t width = 0, height = 0;  // render size
};

struct CompatibilityReport {
  std::string skill;
  std::string robot;
  std::vector<Check> checks;
  std::vector<ActuatorBinding> actuators;
  std::vector<SensorBinding> sensors;
  std::int64_t action_dim = 0;

  bool ok() const;
  std::vector<const Check*> failures() const;
  // One line per check: "PASS|FAIL subject: what; expected X; found Y".
  std::string Format() const;
  nlohmann::json ToJson() const;
};

// The render size a run uses for each camera; by default the robot file's declared size.
struct RenderRequest {
  std::optional<std::int64_t> width;
  std::optional<std::int64_t> height;
};

// Where an ActuatorRef lands in a scene: the index into scene.actuators (the compiled model's
// order), or -1 and the reason: no actuator of that name, none or several driving the joint
// (several: bind one by index, as the message says), an index past the last actuator.
struct ResolvedActuator {
  int index = -1;
  std::string problem;
};
ResolvedActuator ResolveActuator(const ActuatorRef& ref, const SceneSurface& scene);
// A scene actuator for messages: "left/waist", or "#6 (unnamed, drives vx300s_left/...)".
std::string DescribeSceneActuator(const SceneSurface& scene, int index);

// Verifies that `robot` describes `scene`: its joints, cameras and actuators exist, every actuator
// of each group (and each mirror) has a type that serves the group's control mode and drives the
// dof's joint, sits in that MJCF group unless the robot file assigns the groups, and every scene
// actuator belongs to a declared group; a cartesian group's site and base body exist.
std::vector<Check> VerifyRobotAgainstScene(const RobotDescription& robot,
                                           const SceneSurface& scene);

// The full check of a manifest against a robot and its compiled scene.
CompatibilityReport CheckCompatibility(const Manifest& manifest, const RobotDescription& robot,
                                       const SceneSurface& scene, const RenderRequest& render = {});

}  // namespace rsim::manifest
