// The Sawyer's push task: the model and action layout, the reset's ranges, and the reward on
// hand-made states. Its expert's success and every task's reset determinism are checked for all
// embodiments at once (tests/embodiments/experts_test.cc, tasks_test.cc).

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "tests/task_fixture.h"

namespace rsim::embodiments {
namespace {

struct Fixture : testing::TaskFixture {
  Fixture() : TaskFixture("sawyer", "push") {}
  int PuckQpos() const { return model->jnt_qposadr[Id(mjOBJ_JOINT, "puck_joint")]; }
  int GoalMocap() const { return model->body_mocapid[Id(mjOBJ_BODY, "goal")]; }
};

TEST(SawyerPushTest, ModelAndActionLayout) {
  const Fixture f;
  EXPECT_EQ(f.model->nq, 14);  // arm 7, puck 7
  EXPECT_EQ(f.model->nu, 7);
  EXPECT_EQ(f.actions.dim(), 7u);
  EXPECT_EQ(f.spec.Substeps(*f.model), 5);  // 0.0025 s x 5 = 80 Hz
  EXPECT_EQ(f.spec.episode_steps, 500);
}

TEST(SawyerPushTest, ResetDrawsTheGoalInItsRangeAndNeverOnThePuck) {
  const Fixture f;
  const sim::DataPtr a = f.Reset(9);
  const double* goal = a->mocap_pos + 3 * f.GoalMocap();
  EXPECT_GE(goal[1], 0.8);
  EXPECT_LE(goal[1], 0.9);
  // The reset never starts on the goal (the ranges are 10 cm apart in y).
  EXPECT_LT(f.task->Reward(*f.model, *a), 1.0);
}

TEST(SawyerPushTest, RewardOnHandMadeStates) {
  const Fixture f;
  const sim::DataPtr data = f.Reset(3);
  const int puck = f.PuckQpos();
  const double* goal = data->mocap_pos + 3 * f.GoalMocap();
  // 4 cm from the goal: success.
  data->qpos[puck + 0] = goal[0] + 0.04;
  data->qpos[puck + 1] = goal[1];
  mj_forward(f.model.get(), data.get());
  EXPECT_EQ(f.task->Reward(*f.model, *data), 1.0);
  // 6 cm: shaped, just under 0.5.
  data->qpos[puck + 0] = goal[0] + 0.06;
  mj_forward(f.model.get(), data.get());
  EXPECT_NEAR(f.task->Reward(*f.model, *data), 0.5 * (1 - 0.01 / 0.3), 1e-9);
  EXPECT_FALSE(f.task->IsSuccess(f.task->Reward(*f.model, *data)));
  // Far away: 0.
  data->qpos[puck + 1] = goal[1] - 0.5;
  mj_forward(f.model.get(), data.get());
  EXPECT_EQ(f.task->Reward(*f.model, *data), 0.0);
}

}  // namespace
}  // namespace rsim::embodiments
