#include "sim/action_map.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "manifest/robot_description.h"
#include "sim/mujoco_ptr.h"
#include "sim/scene.h"

namespace rsim::sim {
namespace {

// An arm joint and a gripper finger, as ALOHA maps them: the arm in radians (scale 1), the
// gripper normalised 0..1 onto finger travel 0.01844..0.058 m.
constexpr char kModel[] = R"(
<mujoco>
  <worldbody>
    <body><joint name="arm" type="hinge" range="-3 3"/><geom size=".1"/>
      <body pos=".2 0 0"><joint name="finger" type="slide" range="0.021 0.057"/><geom size=".02"/></body>
    </body>
  </worldbody>
  <actuator>
    <position name="arm" joint="arm" kp="10" ctrlrange="-3 3" group="1"/>
    <position name="gripper" joint="finger" kp="10" ctrlrange="0.01844 0.058" group="1"/>
  </actuator>
</mujoco>)";

manifest::RobotDescription Robot() {
  manifest::RobotDescription robot;
  robot.joints = {{.name = "arm", .type = "revolute"},
                  {.name = "gripper", .mjcf_joint = "finger", .type = "prismatic"}};
  manifest::ActionGroup g{
      .group = 1, .control_mode = "joint_position", .vla_action_key = "action", .n_dof = 2};
  g.dofs = {{.joint = "arm", .actuator = {.name = "arm"}},
            {.joint = "gripper",
             .actuator = {.name = "gripper"},
             .scale = 0.03956,
             .offset = 0.01844,
             .gripper_convention = "normalized_open_unit"}};
  robot.action_groups = {g};
  return robot;
}

TEST(ActionMapTest, AffineMapsAndClampCounting) {
  const ModelPtr model = LoadModelFromString(kModel);
  DataPtr data(mj_makeData(model.get()));
  const ActionMap map = ActionMap::BuildAll(*model, Robot());
  ASSERT_EQ(map.dim(), 2u);
  EXPECT_TRUE(map.dofs()[1].is_gripper);

  const std::vector<double> open = {0.5, 1.0};
  EXPECT_EQ(map.Apply(open, *data), 0);
  EXPECT_DOUBLE_EQ(data->ctrl[0], 0.5);
  EXPECT_DOUBLE_EQ(data->ctrl[1], 0.058);
  const std::vector<double> half = {0.0, 0.5};
  map.Apply(half, *data);
  EXPECT_DOUBLE_EQ(data->ctrl[1], 0.01844 + 0.5 * 0.03956);

  // Out of range: clamped to ctrlrange and counted, never silent.
  const std::vector<double> beyond = {4.0, -0.5};
  EXPECT_EQ(map.Apply(beyond, *data), 2);
  EXPECT_DOUBLE_EQ(data->ctrl[0], 3.0);
  EXPECT_DOUBLE_EQ(data->ctrl[1], 0.01844);

  // State is the inverse map of the joint positions.
  data->qpos[0] = -1.25;
  data->qpos[1] = 0.01844 + 0.25 * 0.03956;
  std::vector<double> state(2);
  map.ReadState(*data, state);
  EXPECT_DOUBLE_EQ(state[0], -1.25);
  EXPECT_NEAR(state[1], 0.25, 1e-12);
  EXPECT_NEAR(map.ToAction(1, 0.058), 1.0, 1e-12);
}

TEST(ActionMapTest, MissingActuatorIsAnError) {
  const ModelPtr model = LoadModelFromString(kModel);
  manifest::RobotDescription robot = Robot();
  robot.action_groups[0].dofs[0].actuator = {.name = "nope"};
  EXPECT_THROW(ActionMap::BuildAll(*model, robot), Error);
}

// gym-aloha's way: unnamed actuators, a gripper of two fingers driven +g and -g, a float32
// action unnormalised in float32.
constexpr char kUnnamed[] = R"(
<mujoco>
  <worldbody>
    <body><joint name="arm" type="hinge" range="-3 3"/><geom size=".1"/>
      <body pos=".2 0 0"><joint name="left" type="slide" range="0.021 0.057"/><geom size=".02"/></body>
      <body pos=".3 0 0"><joint name="right" type="slide" range="-0.057 -0.021"/><geom size=".02"/></body>
    </body>
  </worldbody>
  <actuator>
    <position joint="arm" kp="10" ctrlrange="-3 3"/>
    <position joint="left" kp="10" ctrlrange="0.021 0.057"/>
    <position joint="right" kp="10" ctrlrange="-0.057 -0.021"/>
  </actuator>
</mujoco>)";

manifest::RobotDescription UnnamedRobot() {
  manifest::RobotDescription robot;
  robot.actuator_groups = "robot_file";
  robot.joints = {{.name = "arm", .type = "revolute"},
                  {.name = "gripper", .mjcf_joint = "left", .type = "prismatic"}};
  manifest::ActionGroup g{.group = 1,
                          .control_mode = "joint_position",
                          .vla_action_key = "action",
                          .n_dof = 2,
                          .arithmetic = "float32"};
  g.dofs = {{.joint = "arm", .actuator = {.index = 0}},
            {.joint = "gripper",
             .actuator = {.joint = "left"},
             .scale = 0.058 - 0.01844,
             .offset = 0.01844,
             .gripper_convention = "normalized_open_unit",
             .mirrored_by = manifest::ActuatorRef{.joint = "right"}}};
  robot.action_groups = {g};
  return robot;
}

TEST(ActionMapTest, ActuatorsByJointOrIndexWithAMirroredFingerInFloat32) {
  const ModelPtr model = LoadModelFromString(kUnnamed);
  DataPtr data(mj_makeData(model.get()));
  const ActionMap map = ActionMap::BuildAll(*model, UnnamedRobot());
  ASSERT_EQ(map.dim(), 2u);
  EXPECT_EQ(map.dofs()[1].actuator_id, 1);
  EXPECT_EQ(map.dofs()[1].mirror_id, 2);

  const double arm = 0.1, grip = 0.7;  // both float64 values no float32 holds
  EXPECT_EQ(map.Apply(std::vector<double>{arm, grip}, *data), 0);
  EXPECT_EQ(data->ctrl[0], static_cast<double>(static_cast<float>(arm)));
  // NumPy 2 on a float32 action: x * float32(open - close), then + float32(close), in float32.
  const float expected =
      static_cast<float>(grip) * static_cast<float>(0.058 - 0.01844) + static_cast<float>(0.01844);
  EXPECT_EQ(data->ctrl[1], static_cast<double>(expected));
  EXPECT_EQ(data->ctrl[2], -static_cast<double>(expected));
  EXPECT_NE(data->ctrl[1], 0.01844 + grip * (0.058 - 0.01844));  // not the float64 map

  // Each finger clamps to its own range, and each clamp counts.
  EXPECT_EQ(map.Apply(std::vector<double>{0.0, 1.5}, *data), 2);
  EXPECT_DOUBLE_EQ(data->ctrl[1], 0.057);
  EXPECT_DOUBLE_EQ(data->ctrl[2], -0.057);
}

TEST(ActionMapTest, AnUnresolvableActuatorSaysWhy) {
  const ModelPtr model = LoadModelFromString(kUnnamed);
  manifest::RobotDescription robot = UnnamedRobot();
  robot.action_groups[0].dofs[0].actuator = {.index = 3};
  try {
    ActionMap::BuildAll(*model, robot);
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(),
                ::testing::HasSubstr("action group 1: actuator #3: index 3 is past the scene's 3 "
                                     "actuators (0 ... 2)"));
  }
}

}  // namespace
}  // namespace rsim::sim
