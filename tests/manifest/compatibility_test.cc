#include "manifest/compatibility.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>

namespace rsim::manifest {
namespace {

using ::testing::AllOf;
using ::testing::HasSubstr;

RobotDescription TwoDofRobot() {
  RobotDescription robot;
  robot.name = "twodof";
  robot.embodiment_tags = {"custom"};
  robot.joints = {{.name = "j1", .type = "revolute"}, {.name = "j2", .type = "revolute"}};
  robot.cameras = {{.name = "wrist",
                    .width = 128,
                    .height = 96,
                    .fps = 10,
                    .vla_feature_key = "observation.images.wrist"}};
  ActionGroup g{
      .group = 2, .control_mode = "joint_position", .vla_action_key = "action", .n_dof = 2};
  g.dofs = {{.joint = "j1", .actuator = {.name = "a1"}},
            {.joint = "j2", .actuator = {.name = "a2"}}};
  robot.action_groups = {g};
  return robot;
}

SceneSurface TwoDofScene() {
  SceneSurface s;
  s.source = "twodof.xml";
  s.joints = {"j1", "j2"};
  s.actuators = {
      {.name = "a1", .group = 2, .servo = "position", .transmission = "joint", .target = "j1"},
      {.name = "a2", .group = 2, .servo = "position", .transmission = "joint", .target = "j2"}};
  s.cameras = {{"wrist", 45}};
  s.offscreen_width = 640;
  s.offscreen_height = 480;
  return s;
}

std::string Failures(const std::vector<Check>& checks) {
  std::string text;
  for (const Check& c : checks) {
    if (!c.passed) text += c.what + "; expected " + c.expected + "; found " + c.found + "\n";
  }
  return text;
}

TEST(CompatibilityTest, ModesFollowTheActuatorType) {
  EXPECT_THAT(ModesServedBy({.servo = "position", .transmission = "joint"}),
              ::testing::ElementsAre("joint_position", "gripper_position"));
  EXPECT_THAT(ModesServedBy({.servo = "velocity", .transmission = "joint"}),
              ::testing::ElementsAre("joint_velocity"));
  EXPECT_THAT(ModesServedBy({.servo = "motor", .transmission = "joint"}),
              ::testing::ElementsAre("joint_torque"));
  EXPECT_THAT(ModesServedBy({.servo = "position", .transmission = "site"}),
              ::testing::Contains("cartesian_pose"));
}

TEST(CompatibilityTest, RobotFileIsVerifiedAgainstTheCompiledScene) {
  EXPECT_EQ(Failures(VerifyRobotAgainstScene(TwoDofRobot(), TwoDofScene())), "");
  SceneSurface scene = TwoDofScene();
  scene.actuators[0].group = 0;        // not in its declared group
  scene.actuators[1].servo = "motor";  // wrong type for joint_position
  scene.actuators.push_back(
      {.name = "extra", .group = 3, .servo = "motor", .transmission = "joint"});
  scene.cameras.clear();
  const std::string failures = Failures(VerifyRobotAgainstScene(TwoDofRobot(), scene));
  EXPECT_THAT(failures,
              AllOf(HasSubstr("actuator a1 serves group 2 (joint_position); expected MJCF "
                              "group 2"),
                    HasSubstr("found MJCF group 0"),
                    HasSubstr("found motor actuator on a joint (serves joint_torque)"),
                    HasSubstr("scene actuator extra belongs to a declared group"),
                    HasSubstr("camera wrist exists in the scene")));
}

// gym-aloha's scenes name no actuator: a robot file binds them by joint or index, checked
// against the scene, with the actuator each choice landed on in the report.
TEST(CompatibilityTest, ActuatorsResolveByJointOrIndexOrSayWhyNot) {
  SceneSurface scene = TwoDofScene();
  for (auto& a : scene.actuators) a.name.clear();
  scene.actuators[0].group = 0;
  scene.actuators[1].group = 0;
  RobotDescription robot = TwoDofRobot();
  robot.actuator_groups = "robot_file";
  robot.action_groups[0].dofs[0].actuator = {.joint = "j1"};
  robot.action_groups[0].dofs[1].actuator = {.index = 1};
  const std::vector<Check> checks = VerifyRobotAgainstScene(robot, scene);
  EXPECT_EQ(Failures(checks), "");
  const auto by_joint = std::find_if(checks.begin(), checks.end(), [](const Check& c) {
    return c.what == "the actuator driving joint 'j1' serves group 2 (joint_position)";
  });
  ASSERT_NE(by_joint, checks.end());
  EXPECT_EQ(by_joint->found, "#0 (unnamed, drives j1); ");

  EXPECT_EQ(ResolveActuator({.index = 2}, scene).problem,
            "index 2 is past the scene's 2 actuators (0 ... 1)");
  EXPECT_EQ(ResolveActuator({.joint = "j9"}, scene).problem,
            "no actuator drives joint 'j9' in twodof.xml");
  scene.actuators.push_back({.servo = "position", .transmission = "joint", .target = "j1"});
  EXPECT_EQ(ResolveActuator({.joint = "j1"}, scene).problem,
            "ambiguous: 2 actuators drive joint 'j1' (#0 (unnamed, drives j1), #2 (unnamed, "
            "drives j1)); bind one by index, e.g. {index: 0}");
  // With the groups taken from MJCF, group 0 is not group 2.
  robot.actuator_groups = "mjcf";
  robot.action_groups[0].dofs[0].actuator = {.index = 0};
  EXPECT_THAT(Failures(VerifyRobotAgainstScene(robot, scene)),
              AllOf(HasSubstr("actuator #0 serves group 2 (joint_position); expected MJCF group "
                              "2, an actuator serving joint_position, driving j1; found #0 "
                              "(unnamed, drives j1); MJCF group 0"),
                    HasSubstr("scene actuator #2 (unnamed, drives j1) belongs to a declared "
                              "group")));
}

TEST(CompatibilityTest, AMirrorMustBeAServoToo) {
  SceneSurface scene = TwoDofScene();
  scene.actuators.push_back(
      {.name = "mirror", .group = 2, .servo = "motor", .transmission = "joint", .target = "j3"});
  RobotDescription robot = TwoDofRobot();
  robot.action_groups[0].dofs[1].mirrored_by = ActuatorRef{.name = "mirror"};
  EXPECT_THAT(Failures(VerifyRobotAgainstScene(robot, scene)),
              HasSubstr("actuator mirror mirrors j2 in group 2 (joint_position); expected MJCF "
                        "group 2, an actuator serving joint_position; found motor actuator on a "
                        "joint (serves joint_torque)"));
}

TEST(CompatibilityTest, ActuatorDrivingTheWrongJointIsAMismatch) {
  SceneSurface scene = TwoDofScene();
  scene.actuators[0].target = "j2";
  EXPECT_THAT(Failures(VerifyRobotAgainstScene(TwoDofRobot(), scene)),
              HasSubstr("drives joint j2"));
}

Manifest CustomSkill(std::int64_t n_dof, std::string kind, std::string key) {
  Manifest m;
  m.name = "me/custom-skill";
  m.embodiment_tags = {"custom"};
  ActuatorRequirement a{.kind = std::move(kind), .n_dof = n_dof, .vla_action_key = "action"};
  a.control_mode_semantics.mode = "absolute";
  m.actuators_required = {a};
  m.embodiment_extra =
      EmbodimentExtra{{{.modality = "rgb", .vla_feature_key = std::move(key)}}, {a}};
  return m;
}

TEST(CompatibilityTest, CustomRigFitsAndEachFaultIsNamed) {
  const auto fits = CheckCompatibility(CustomSkill(2, "joint_position", "observation.images.wrist"),
                                       TwoDofRobot(), TwoDofScene());
  EXPECT_TRUE(fits.ok()) << fits.Format();
  EXPECT_EQ(fits.action_dim, 2);

  const auto wrong_dof = CheckCompatibility(
      CustomSkill(3, "joint_position", "observation.images.wrist"), TwoDofRobot(), TwoDofScene());
  EXPECT_THAT(wrong_dof.Format(), HasSubstr("FAIL actuators_required[0] joint_position: n_dof; "
                                            "expected 3; found 2 in group 2"));
  const auto wrong_kind = CheckCompatibility(
      CustomSkill(2, "joint_velocity", "observation.images.wrist"), TwoDofRobot(), TwoDofScene());
  EXPECT_THAT(wrong_kind.Format(), HasSubstr("FAIL actuators_required[0] joint_velocity: the robot "
                                             "advertises a group of this kind"));
  const auto no_camera = CheckCompatibility(
      CustomSkill(2, "joint_position", "observation.images.top"), TwoDofRobot(), TwoDofScene());
  EXPECT_THAT(no_camera.Format(), AllOf(HasSubstr("FAIL sensor observation.images.top: a camera "
                                                  "with this feature key"),
                                        HasSubstr("observation.images.wrist")));
}

TEST(CompatibilityTest, TagsMustMeetUnlessAny) {
  Manifest m = CustomSkill(2, "joint_position", "observation.images.wrist");
  m.embodiment_tags = {"aloha"};
  m.embodiment_extra.reset();
  EXPECT_THAT(
      CheckCompatibility(m, TwoDofRobot(), TwoDofScene()).Format(),
      HasSubstr("FAIL embodiment: the skill's embodiment tags include the robot's; expected "
                "one of [custom] (or any); found [aloha]"));
  m.embodiment_tags = {"any"};
  EXPECT_TRUE(CheckCompatibility(m, TwoDofRobot(), TwoDofScene()).ok());
}

// A two-mode arm: group 2's joints as positions, or group 3's end-effector delta over them.
RobotDescription TwoModeRobot() {
  RobotDescription robot = TwoDofRobot();
  ActionGroup cartesian{
      .group = 3, .control_mode = "cartesian_delta", .vla_action_key = "action", .n_dof = 6};
  cartesian.controller = CartesianController{.drives_group = 2,
                                             .site = "tool",
                                             .frame = "base",
                                             .frame_body = "base_link",
                                             .rotation = "axis_angle"};
  robot.action_groups.push_back(cartesian);
  return robot;
}

SceneSurface TwoModeScene() {
  SceneSurface s = TwoDofScene();
  s.sites = {"tool"};
  s.bodies = {"world", "base_link"};
  return s;
}

Manifest TwoModeSkill(std::vector<ActuatorRequirement> actuators) {
  Manifest m;
  m.name = "me/two-mode-skill";
  m.embodiment_tags = {"custom"};
  m.actuators_required = std::move(actuators);
  return m;
}

ActuatorRequirement Delta(std::string frame = "base") {
  ActuatorRequirement a{.kind = "cartesian_delta"};
  a.control_mode_semantics.mode = "delta";
  a.control_mode_semantics.reference_frame = std::move(frame);
  return a;
}

ActuatorRequirement Joints() {
  ActuatorRequirement a{.kind = "joint_position"};
  a.control_mode_semantics.mode = "absolute";
  return a;
}

TEST(CompatibilityTest, AMultiModeRobotBindsTheDeclaredKind) {
  const auto cartesian =
      CheckCompatibility(TwoModeSkill({Delta()}), TwoModeRobot(), TwoModeScene());
  ASSERT_TRUE(cartesian.ok()) << cartesian.Format();
  ASSERT_EQ(cartesian.actuators.size(), 1u);
  EXPECT_EQ(cartesian.actuators[0].group, 3);
  EXPECT_EQ(cartesian.actuators[0].n_dof, 6);  // filled from the group
  EXPECT_THAT(cartesian.Format(),
              HasSubstr("PASS actuators_required[0] cartesian_delta: controller; expected ; found "
                        "differential IK (damped least squares, lambda 0.05, 5 iterations) at "
                        "site tool onto group 2's 2 joints; frame base (base_link)"));
  // The frame may be named by the keyword or by the base body.
  EXPECT_TRUE(
      CheckCompatibility(TwoModeSkill({Delta("base_link")}), TwoModeRobot(), TwoModeScene()).ok());

  const auto joints = CheckCompatibility(TwoModeSkill({Joints()}), TwoModeRobot(), TwoModeScene());
  ASSERT_TRUE(joints.ok()) << joints.Format();
  EXPECT_EQ(joints.actuators[0].group, 2);
  EXPECT_EQ(joints.actuators[0].controller, "");
}

TEST(CompatibilityTest, AKindTheRobotLacksListsTheModesItOffers) {
  ActuatorRequirement torque{.kind = "joint_torque"};
  torque.control_mode_semantics.mode = "absolute";
  EXPECT_THAT(CheckCompatibility(TwoModeSkill({torque}), TwoModeRobot(), TwoModeScene()).Format(),
              HasSubstr("FAIL actuators_required[0] joint_torque: the robot advertises a group of "
                        "this kind; expected a joint_torque action group; found the robot offers "
                        "modes joint_position, cartesian_delta; groups: joint_position (group 2, "
                        "2 dof, key action), cartesian_delta (group 3, 6 dof, key action)"));
  // A cartesian skill on a joint-only robot, and the other way round on a cartesian-only one.
  EXPECT_THAT(CheckCompatibility(TwoModeSkill({Delta()}), TwoDofRobot(), TwoDofScene()).Format(),
              HasSubstr("FAIL actuators_required[0] cartesian_delta: the robot advertises a group "
                        "of this kind; expected a cartesian_delta action group; found the robot "
                        "offers modes joint_position;"));
  ActuatorRequirement pose{.kind = "cartesian_pose"};
  pose.control_mode_semantics.mode = "absolute";
  pose.control_mode_semantics.reference_frame = "base";
  EXPECT_THAT(CheckCompatibility(TwoModeSkill({pose}), TwoModeRobot(), TwoModeScene()).Format(),
              HasSubstr("found the robot offers modes joint_position, cartesian_delta;"));
}

TEST(CompatibilityTest, TwoGroupsOverTheSameJointsAreRefused) {
  const auto both =
      CheckCompatibility(TwoModeSkill({Joints(), Delta()}), TwoModeRobot(), TwoModeScene());
  EXPECT_FALSE(both.ok());
  EXPECT_THAT(
      both.Format(),
      HasSubstr("FAIL actuators_required[1] cartesian_delta: drives joints no other bound "
                "group drives; expected one bound group per joint; found group 3 "
                "(cartesian_delta) and group 2 both drive j1, j2; bind one mode per joint"));
}

TEST(CompatibilityTest, ACartesianGroupTakesDeltasInItsFrame) {
  ActuatorRequirement absolute = Delta();
  absolute.control_mode_semantics.mode = "absolute";
  EXPECT_THAT(
      CheckCompatibility(TwoModeSkill({absolute}), TwoModeRobot(), TwoModeScene()).Format(),
      HasSubstr("FAIL actuators_required[0] cartesian_delta: control mode semantics; expected "
                "absolute; found group 3 takes delta commands"));
  EXPECT_THAT(
      CheckCompatibility(TwoModeSkill({Delta("world")}), TwoModeRobot(), TwoModeScene()).Format(),
      HasSubstr("FAIL actuators_required[0] cartesian_delta: reference frame; expected world; "
                "found group 3 commands in frame base (body base_link)"));
}

TEST(CompatibilityTest, ACartesianGroupsSiteAndBaseMustExist) {
  SceneSurface scene = TwoModeScene();
  scene.sites.clear();
  scene.bodies = {"world"};
  EXPECT_THAT(Failures(VerifyRobotAgainstScene(TwoModeRobot(), scene)),
              AllOf(HasSubstr("group 3 (cartesian_delta) controller site tool exists in the "
                              "scene; expected MJCF site 'tool'; found no such site in twodof.xml"),
                    HasSubstr("group 3 (cartesian_delta) controller base body base_link exists in "
                              "the scene; expected MJCF body 'base_link'")));
}

}  // namespace
}  // namespace rsim::manifest
