#include "manifest/compatibility.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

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
  g.dofs = {{.joint = "j1", .actuator = "a1"}, {.joint = "j2", .actuator = "a2"}};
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

}  // namespace
}  // namespace rsim::manifest
