// The Franka Panda's pick_place task: the layout, the reset's ranges, the reward stages on
// hand-made states, and an expert that refuses an action without its gripper. Success and
// determinism are checked for every task (tests/embodiments/experts_test.cc, tasks_test.cc).

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "tests/task_fixture.h"

#include "core/error.h"

namespace rsim::embodiments {
namespace {

using ::testing::HasSubstr;

struct Fixture : testing::TaskFixture {
  Fixture() : TaskFixture("franka_panda", "pick_place") {}
};

TEST(FrankaPickPlaceTest, ModelAndActionLayout) {
  const Fixture f;
  EXPECT_EQ(f.model->nq, 23);  // arm 7, fingers 2, cube 7, basket 7
  EXPECT_EQ(f.model->nu, 8);
  ASSERT_EQ(f.actions.dim(), 8u);
  EXPECT_FALSE(f.actions.dofs()[6].is_gripper);
  EXPECT_TRUE(f.actions.dofs()[7].is_gripper);
  EXPECT_EQ(f.spec.Substeps(*f.model), 25);
  EXPECT_EQ(f.task->max_reward(), 3);
}

TEST(FrankaPickPlaceTest, ResetIsWithinTheRangesAndScoresZero) {
  const Fixture f;
  const sim::DataPtr a = f.Reset(5);
  const int cube = f.model->jnt_qposadr[f.Id(mjOBJ_JOINT, "cube_joint")];
  EXPECT_GE(a->qpos[cube], 0.42);
  EXPECT_LE(a->qpos[cube], 0.6);
  EXPECT_EQ(f.task->Reward(*f.model, *a), 0);
}

TEST(FrankaPickPlaceTest, RewardOnHandMadeStates) {
  const Fixture f;
  const sim::DataPtr data = f.Reset(1);
  const int cube = f.model->jnt_qposadr[f.Id(mjOBJ_JOINT, "cube_joint")];
  const int basket = f.model->jnt_qposadr[f.Id(mjOBJ_JOINT, "basket_joint")];
  // The cube dropped just above the basket's floor: it settles inside, untouched: stage 3.
  data->qpos[cube + 0] = data->qpos[basket + 0] + 0.02;
  data->qpos[cube + 1] = data->qpos[basket + 1] - 0.01;
  data->qpos[cube + 2] = data->qpos[basket + 2] + 0.006 + 0.025 + 0.002;
  mj_forward(f.model.get(), data.get());
  for (int i = 0; i < 250; ++i) mj_step(f.model.get(), data.get());
  EXPECT_EQ(f.task->Reward(*f.model, *data), 3);
  EXPECT_TRUE(f.task->IsSuccess(f.task->Reward(*f.model, *data)));
  // Held in the air over the basket (no contacts, falling): stage 2, not success.
  data->qpos[cube + 2] = data->qpos[basket + 2] + 0.2;
  mju_zero(data->qvel, f.model->nv);
  mj_forward(f.model.get(), data.get());
  EXPECT_EQ(f.task->Reward(*f.model, *data), 2);
  // On the table beside the basket: 0.
  data->qpos[cube + 0] = data->qpos[basket + 0];
  data->qpos[cube + 1] = data->qpos[basket + 1] - 0.2;
  data->qpos[cube + 2] = 0.025;
  mj_forward(f.model.get(), data.get());
  EXPECT_EQ(f.task->Reward(*f.model, *data), 0);
}

TEST(FrankaPickPlaceTest, ExpertNeedsTheGripperGroupBound) {
  const Fixture f;
  // Bound without the gripper group (as a joint_position-only skill binds it): refused, naming
  // what it found.
  const manifest::ActuatorBinding arm{0, 1, 7, "action", 0};
  const sim::ActionMap arm_only = sim::ActionMap::Build(*f.model, f.robot.robot, {arm});
  const policies::PolicyContext no_gripper{*f.model, f.spec, arm_only};
  try {
    f.registration.expert.create(no_gripper);
    FAIL() << "the expert accepted an action without the gripper";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("scripted_pick_place: the action does not fit (found 7 arm "
                                    "DoFs and 0 gripper DoFs)"));
  }
}

}  // namespace
}  // namespace rsim::embodiments
