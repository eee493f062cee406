// The SO-100 follower's pick_lift task: LeRobot's six-joint action layout, the reset's ranges,
// and the reward stages on hand-made states (a cube squeezed between the jaws and held).
// The expert's success and the reset's determinism are checked for every task
// (tests/embodiments/experts_test.cc, tasks_test.cc).

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdint>
#include <string>
#include <vector>

#include "tests/task_fixture.h"

namespace rsim::embodiments {
namespace {

struct PickLift : testing::TaskFixture {
  PickLift()
      : TaskFixture("so100_follower", "pick_lift"),
        cube(model->jnt_qposadr[Id(mjOBJ_JOINT, "cube_joint")]) {}
  int cube;  // qpos address of the cube's free joint
};

TEST(So100PickLiftTest, LayoutIsLeRobotsSixJointAction) {
  const PickLift f;
  EXPECT_EQ(f.model->nq, 13);  // 6 joints + the cube's free joint
  EXPECT_EQ(f.model->nu, 6);
  EXPECT_EQ(f.substeps, 20);  // 30 Hz at 1/600 s
  EXPECT_EQ(f.task->max_reward(), 4);
  const std::vector<std::string> order = {"shoulder_pan", "shoulder_lift", "elbow_flex",
                                          "wrist_flex",   "wrist_roll",    "gripper"};
  ASSERT_EQ(f.actions.dim(), order.size());
  for (std::size_t i = 0; i < order.size(); ++i) {
    EXPECT_EQ(f.actions.dofs()[i].joint, order[i]);
    EXPECT_EQ(f.actions.dofs()[i].scale, 1.0);  // joint angles, the jaw included
    EXPECT_FALSE(f.actions.dofs()[i].is_gripper);
  }
}

TEST(So100PickLiftTest, ResetIsWithinTheRangesAndScoresZero) {
  const PickLift f;
  for (std::uint64_t seed = 0; seed < 20; ++seed) {
    const sim::DataPtr a = f.Reset(seed);
    EXPECT_GE(a->qpos[f.cube + 0], -0.08);
    EXPECT_LE(a->qpos[f.cube + 0], 0.08);
    EXPECT_GE(a->qpos[f.cube + 1], -0.25);
    EXPECT_LE(a->qpos[f.cube + 1], -0.16);
    EXPECT_EQ(f.task->Reward(*f.model, *a), 0) << "seed " << seed;
  }
}

TEST(So100PickLiftTest, RewardStagesOnHandMadeStates) {
  const PickLift f;
  const sim::DataPtr data = f.Reset(0);
  // Lifted 10 cm but touching nothing (falling): 0.
  data->qpos[f.cube + 0] = 0.1;
  data->qpos[f.cube + 2] = 0.1125;
  mj_forward(f.model.get(), data.get());
  EXPECT_EQ(f.task->Reward(*f.model, *data), 0);

  // The cube between the jaws at home (8.7 cm up; jaw at 0.25 rad, a little wider than the cube),
  // the jaw commanded shut: it is squeezed and held, so a jaw touches it off the table and it is
  // >= 5 cm above its rest: success.
  const int site = mj_name2id(f.model.get(), mjOBJ_SITE, "gripper_site");
  const int jaw = f.actions.dofs()[5].qpos_address;
  data->qpos[jaw] = 0.25;
  mj_forward(f.model.get(), data.get());
  for (int k = 0; k < 3; ++k) data->qpos[f.cube + k] = data->site_xpos[3 * site + k];
  data->ctrl[f.actions.dofs()[5].actuator_id] = -0.17;
  mj_forward(f.model.get(), data.get());
  for (int i = 0; i < 600; ++i) mj_step(f.model.get(), data.get());
  const double reward = f.task->Reward(*f.model, *data);
  EXPECT_EQ(reward, 4);
  EXPECT_TRUE(f.task->IsSuccess(reward));
  EXPECT_GT(data->qpos[f.cube + 2], 0.0125 + 0.05);

  // Back on the table, clear of the jaws: 0.
  data->qpos[f.cube + 0] = 0.1;
  data->qpos[f.cube + 1] = -0.3;
  data->qpos[f.cube + 2] = 0.0125;
  mj_forward(f.model.get(), data.get());
  EXPECT_EQ(f.task->Reward(*f.model, *data), 0);
}

}  // namespace
}  // namespace rsim::embodiments
