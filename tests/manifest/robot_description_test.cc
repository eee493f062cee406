#include "manifest/robot_description.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "tests/manifest/test_util.h"
#include "tests/temp_path.h"

namespace rsim::manifest {
namespace {

using ::testing::AllOf;
using ::testing::HasSubstr;
using testing::InputErrorFrom;
using testing::WithKey;

constexpr char kRobot[] = R"(name: twolink
description: A two-joint test arm.
embodiment_kind: manipulator
embodiment_tags: [custom]
mjcf: robot.xml
joints: [{name: j1, type: revolute, role: arm, range: [-1, 1]}, {name: j2, type: revolute}, {name: finger, mjcf_joint: finger_left, type: prismatic, role: gripper}]
cameras: [{name: top, width: 64, height: 48, fps: 10, vla_feature_key: observation.images.top}]
action_groups: [{group: 1, control_mode: joint_position, vla_action_key: action, n_dof: 3, dofs: [{joint: j1, actuator: a1}, {joint: j2, actuator: a2}, {joint: finger, actuator: grip, scale: 0.04, offset: 0.01, gripper_convention: normalized_open_unit}]}]
state: {group: 1}
)";

class RobotDescriptionTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = rsim::testing::UniqueTempPath("rsim_robot_test");
    std::filesystem::create_directories(dir_);
    std::ofstream(dir_ / "robot.xml") << "<mujoco/>";
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  LoadedRobot Parse(const std::string& yaml) {
    return ParseRobot(LoadYamlString(yaml, (dir_ / "robot.yaml").string()));
  }
  std::string ErrorOf(const std::string& yaml) {
    return InputErrorFrom([&] { Parse(yaml); });
  }
  std::filesystem::path dir_;
};

TEST_F(RobotDescriptionTest, ParsesGroupsAndResolvesTheMjcf) {
  const LoadedRobot loaded = Parse(kRobot);
  ASSERT_EQ(loaded.robot.action_groups.size(), 1u);
  EXPECT_EQ(loaded.robot.action_groups[0].joint_order(),
            (std::vector<std::string>{"j1", "j2", "finger"}));
  EXPECT_DOUBLE_EQ(loaded.robot.action_groups[0].dofs[2].scale, 0.04);
  EXPECT_EQ(loaded.robot.FindJoint("finger")->mjcf_name(), "finger_left");
  EXPECT_EQ(loaded.mjcf_path, dir_ / "robot.xml");
}

// MJCF as others write it: an actuator by the joint it drives or by index, a mirrored finger,
// float32 arithmetic, groups assigned by the robot file.
TEST_F(RobotDescriptionTest, ActuatorsByJointOrIndexAndMirrors) {
  const std::string groups =
      "action_groups: [{group: 1, control_mode: joint_position, vla_action_key: action, n_dof: 3, "
      "arithmetic: float32, dofs: [{joint: j1, actuator: {joint: vx/j1}}, {joint: j2, actuator: "
      "{index: 4}}, {joint: finger, actuator: {joint: vx/left}, mirrored_by: {joint: vx/right}, "
      "scale: 0.04, offset: 0.01, gripper_convention: normalized_open_unit}]}]";
  const LoadedRobot loaded =
      Parse(WithKey(kRobot, "action_groups", groups) + "actuator_groups: robot_file\n");
  const ActionGroup& g = loaded.robot.action_groups[0];
  EXPECT_EQ(loaded.robot.actuator_groups, "robot_file");
  EXPECT_EQ(g.arithmetic, "float32");
  EXPECT_EQ(g.dofs[0].actuator, (ActuatorRef{.joint = "vx/j1"}));
  EXPECT_EQ(g.dofs[1].actuator, (ActuatorRef{.index = 4}));
  EXPECT_EQ(g.dofs[2].mirrored_by, (ActuatorRef{.joint = "vx/right"}));
  EXPECT_EQ(g.dofs[2].actuator.Describe(), "the actuator driving joint 'vx/left'");
  EXPECT_EQ(Parse(kRobot).robot.action_groups[0].dofs[0].actuator, (ActuatorRef{.name = "a1"}));

  const std::string both =
      "action_groups: [{group: 1, control_mode: joint_position, "
      "vla_action_key: action, n_dof: 1, dofs: [{joint: j1, actuator: "
      "{joint: vx/j1, index: 0}}]}]";
  EXPECT_THAT(ErrorOf(WithKey(kRobot, "action_groups", both)),
              AllOf(HasSubstr("action_groups[0].dofs[0].actuator: an actuator is chosen by one "
                              "of joint or index; got both"),
                    HasSubstr("{joint: J} or {index: N}")));
  const std::string index =
      "action_groups: [{group: 1, control_mode: joint_position, "
      "vla_action_key: action, n_dof: 1, dofs: [{joint: j1, actuator: "
      "{index: -1}}]}]";
  EXPECT_THAT(ErrorOf(WithKey(kRobot, "action_groups", index)),
              HasSubstr("action_groups[0].dofs[0].actuator.index: out of range; got -1"));
  const std::string twice =
      "action_groups: [{group: 1, control_mode: joint_position, "
      "vla_action_key: action, n_dof: 2, dofs: [{joint: j1, actuator: "
      "{index: 2}}, {joint: j2, actuator: a2, mirrored_by: {index: 2}}]}]";
  EXPECT_THAT(ErrorOf(WithKey(kRobot, "action_groups", twice)),
              HasSubstr("action_groups[0].dofs[1].mirrored_by: actuator bound twice; got "
                        "actuator #2"));
  const std::string by_number =
      "action_groups: [{group: 1, control_mode: joint_position, "
      "vla_action_key: action, n_dof: 1, dofs: [{joint: j1, actuator: "
      "\"0\"}]}]";
  EXPECT_THAT(ErrorOf(WithKey(kRobot, "action_groups", by_number)),
              AllOf(HasSubstr("action_groups[0].dofs[0].actuator: malformed actuator; got "
                              "\"0\"; expected an actuator name (letters, digits, _./-), "
                              "{joint: J} or {index: N}"),
                    HasSubstr("an actuator chosen by index is written {index: 0}")));
  EXPECT_THAT(ErrorOf(std::string(kRobot) + "actuator_groups: scene\n"),
              HasSubstr("actuator_groups: unknown actuator group source; got scene"));
}

TEST_F(RobotDescriptionTest, UnknownKeysAreRefused) {
  // The reference silently drops unknown robot keys; rsim does not.
  EXPECT_THAT(ErrorOf(std::string(kRobot) + "sensor: []\n"),
              AllOf(HasSubstr("robot.yaml:10:1: error: sensor: unknown key 'sensor'")));
  EXPECT_THAT(ErrorOf(WithKey(kRobot, "cameras",
                              "cameras: [{name: top, width: 64, height: 48, fps: 10, "
                              "vla_feature_key: k, fov: 3}]")),
              HasSubstr("cameras[0].fov: unknown key 'fov'"));
}

TEST_F(RobotDescriptionTest, CrossFieldRules) {
  const std::string groups =
      "action_groups: [{group: 1, control_mode: joint_position, vla_action_key: action, n_dof: 4, "
      "dofs: [{joint: j1, actuator: a1}, {joint: j3, actuator: a1}]}]";
  const std::string error = ErrorOf(WithKey(kRobot, "action_groups", groups));
  EXPECT_THAT(error,
              AllOf(HasSubstr("action_groups[0].n_dof: n_dof differs from the number of dofs; "
                              "got 4; expected 2"),
                    HasSubstr("action_groups[0].dofs[1].joint: unknown joint; got 'j3'"),
                    HasSubstr("action_groups[0].dofs[1].actuator: actuator bound twice")));
  EXPECT_THAT(ErrorOf(WithKey(kRobot, "state", "state: {group: 2}")),
              HasSubstr("state.group: state names an undeclared action group; got 2"));
  EXPECT_THAT(ErrorOf(WithKey(kRobot, "mjcf", "mjcf: ../elsewhere/robot.xml")),
              HasSubstr("mjcf: MJCF path leaves the robot's folder"));
  EXPECT_THAT(ErrorOf(WithKey(kRobot, "mjcf", "mjcf: missing.xml")),
              HasSubstr("mjcf: MJCF file not found"));
}

// A second mode over group 1's joints: a cartesian_delta group with its controller.
constexpr char kJointGroup[] =
    "{group: 1, control_mode: joint_position, vla_action_key: action, n_dof: 2, dofs: [{joint: "
    "j1, actuator: a1}, {joint: j2, actuator: a2}]}";

std::string WithCartesian(const std::string& cartesian) {
  return WithKey(kRobot, "action_groups",
                 "action_groups: [" + std::string(kJointGroup) + ", " + cartesian + "]");
}

TEST_F(RobotDescriptionTest, ACartesianGroupDeclaresItsController) {
  const LoadedRobot loaded = Parse(WithCartesian(
      "{group: 3, control_mode: cartesian_delta, vla_action_key: action, n_dof: 6, controller: "
      "{drives_group: 1, site: tool, frame: base, frame_body: base, rotation: axis_angle, "
      "position_scale: 0.05, rotation_scale: 0.5, action_clip: 1, posture: [0, 0.5], "
      "nullspace_gain: 0.1, convention: \"robosuite OSC_POSE\"}}"));
  const ActionGroup& g = loaded.robot.action_groups[1];
  ASSERT_TRUE(g.controller.has_value());
  EXPECT_EQ(g.controller->drives_group, 1);
  EXPECT_EQ(g.controller->ActionDim(), 6);
  EXPECT_EQ(*g.controller->action_clip, 1.0);
  EXPECT_EQ(loaded.robot.MovedJoints(g), (std::vector<std::string>{"j1", "j2"}));
  EXPECT_THAT(DescribeController(g, loaded.robot),
              AllOf(HasSubstr("at site tool onto group 1's 2 joints; frame base (base)"),
                    HasSubstr("0.05 m and 0.5 rad per unit, actions clipped to +-1"),
                    HasSubstr("null-space pull to its posture, gain 0.1")));
}

TEST_F(RobotDescriptionTest, CartesianGroupRules) {
  EXPECT_THAT(ErrorOf(WithCartesian(
                  "{group: 3, control_mode: cartesian_delta, vla_action_key: action, n_dof: 6}")),
              HasSubstr("action_groups[1].control_mode: a cartesian group needs a controller; got "
                        "cartesian_delta"));
  const std::string error = ErrorOf(WithCartesian(
      "{group: 3, control_mode: cartesian_delta, vla_action_key: action, n_dof: 6, controller: "
      "{drives_group: 2, site: tool, frame: base, rotation: quaternion}}"));
  EXPECT_THAT(error,
              AllOf(HasSubstr("action_groups[1].n_dof: n_dof differs from the controller's "
                              "action; got 6; expected 7 (3 position + rotation 'quaternion')"),
                    HasSubstr("action_groups[1].controller.drives_group: the controller must "
                              "drive a joint_position group; got 2"),
                    HasSubstr("action_groups[1].controller.frame_body: frame base needs the "
                              "base body"),
                    HasSubstr("action_groups[1].controller.rotation: rotation form not offered "
                              "for cartesian_delta; got quaternion; expected axis_angle, rpy or "
                              "none")));
  EXPECT_THAT(ErrorOf(WithCartesian(
                  "{group: 3, control_mode: cartesian_delta, vla_action_key: action, n_dof: 6, "
                  "controller: {drives_group: 1, site: tool, frame: world, rotation: rpy, "
                  "posture: [0, 0, 0]}}")),
              HasSubstr("action_groups[1].controller.posture: one posture value per driven "
                        "joint; got 3 values; expected 2 (group 1's joints)"));
  EXPECT_THAT(ErrorOf(WithKey(kRobot, "action_groups",
                              "action_groups: [{group: 1, control_mode: joint_position, "
                              "vla_action_key: action, n_dof: 1, dofs: [{joint: j1, actuator: "
                              "a1}], controller: {drives_group: 1, site: tool, frame: world, "
                              "rotation: none}}]")),
              HasSubstr("action_groups[0].controller: only cartesian groups have a controller"));
  EXPECT_THAT(ErrorOf(WithCartesian(
                  "{group: 3, control_mode: cartesian_pose, vla_action_key: action, n_dof: 6, "
                  "controller: {drives_group: 1, site: tool, frame: ee, rotation: axis_angle}}")),
              HasSubstr("action_groups[1].controller.frame: an absolute pose cannot be in the "
                        "moving ee frame"));
}

TEST_F(RobotDescriptionTest, AMocapWeldControllerTakesAWorldPositionDelta) {
  const std::string mocap =
      "action_groups: [{group: 1, control_mode: cartesian_delta, vla_action_key: action, n_dof: "
      "3, arithmetic: float32, controller: {type: mocap_weld, mocap_body: mocap, mocap_quat: [1, "
      "0, 1, 0], site: tool, frame: world, rotation: none, position_scale: 0.01, action_clip: "
      "1}}]";
  const LoadedRobot loaded = Parse(WithKey(kRobot, "action_groups", mocap));
  const ActionGroup& g = loaded.robot.action_groups[0];
  EXPECT_TRUE(loaded.robot.MovedJoints(g).empty());  // it moves a body, no joint
  EXPECT_EQ(DescribeController(g, loaded.robot),
            "mocap weld: mocap body mocap moves by 0.01 m per unit, actions clipped to +-1, in "
            "float32; site tool reports the pose");
  EXPECT_THAT(ErrorOf(WithKey(kRobot, "action_groups",
                              "action_groups: [{group: 1, control_mode: cartesian_delta, "
                              "vla_action_key: action, n_dof: 6, controller: {type: mocap_weld, "
                              "site: tool, frame: base, frame_body: b, rotation: axis_angle}}]")),
              AllOf(HasSubstr("action_groups[0].controller.mocap_body: a mocap_weld controller "
                              "names its mocap body"),
                    HasSubstr("action_groups[0].controller: a mocap_weld controller takes a "
                              "position delta in the world; got cartesian_delta, rotation "
                              "axis_angle, frame base")));
}

}  // namespace
}  // namespace rsim::manifest
