// push_to_target on the UR5e and the UR10e (one task class, one expert): the model facts, and the
// reward and success on hand-made states. The expert's success, the hold baseline's failure and
// the reset's determinism are checked for every task (tests/embodiments/experts_test.cc,
// tasks_test.cc).

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "tests/task_fixture.h"

namespace rsim::embodiments {
namespace {

struct Fixture : testing::TaskFixture {
  explicit Fixture(const std::string& embodiment)
      : TaskFixture(embodiment, "push_to_target"), data(Reset(0)) {}
  int BlockAdr() const { return model->jnt_qposadr[Id(mjOBJ_JOINT, "block_joint")]; }
  int GoalMocap() const { return model->body_mocapid[Id(mjOBJ_BODY, "goal")]; }
  sim::DataPtr data;
};

class UrPushTest : public ::testing::TestWithParam<std::string> {};

TEST_P(UrPushTest, ModelFacts) {
  Fixture f(GetParam());
  EXPECT_EQ(f.model->nu, 6);
  EXPECT_EQ(f.model->nq, 13);  // 6 arm + block free joint
  EXPECT_EQ(f.actions.dim(), 6u);
  EXPECT_EQ(f.substeps, 25);  // 20 Hz at 0.002 s
  for (int i = 0; i < f.model->nu; ++i) EXPECT_EQ(f.model->actuator_group[i], 1);
}

TEST_P(UrPushTest, RewardAndSuccessOnHandMadeStates) {
  Fixture f(GetParam());
  f.task->Reset(*f.model, *f.data, 7);
  const double* goal = f.data->mocap_pos + 3 * f.GoalMocap();
  const int adr = f.BlockAdr();
  // At the reset the block is at least 0.1 m from the goal: no success, partial reward.
  const double d0 = std::hypot(f.data->qpos[adr] - goal[0], f.data->qpos[adr + 1] - goal[1]);
  EXPECT_GE(d0, 0.1);
  double r = f.task->Reward(*f.model, *f.data);
  EXPECT_NEAR(r, 0.5 * std::max(0.0, 1.0 - d0 / 0.3), 1e-3);
  EXPECT_FALSE(f.task->IsSuccess(r));
  // Block 3 cm from the goal, resting: success.
  f.data->qpos[adr] = goal[0] + 0.03;
  f.data->qpos[adr + 1] = goal[1];
  mj_forward(f.model.get(), f.data.get());
  r = f.task->Reward(*f.model, *f.data);
  EXPECT_EQ(r, 1.0);
  EXPECT_TRUE(f.task->IsSuccess(r));
  // 6 cm away: not yet.
  f.data->qpos[adr] = goal[0] + 0.06;
  mj_forward(f.model.get(), f.data.get());
  EXPECT_FALSE(f.task->IsSuccess(f.task->Reward(*f.model, *f.data)));
  // On the goal but lifted 5 cm off the table: not resting, no success.
  f.data->qpos[adr] = goal[0];
  f.data->qpos[adr + 2] = 0.075;
  mj_forward(f.model.get(), f.data.get());
  EXPECT_FALSE(f.task->IsSuccess(f.task->Reward(*f.model, *f.data)));
}

INSTANTIATE_TEST_SUITE_P(Arms, UrPushTest, ::testing::Values("ur5e", "ur10e"));

}  // namespace
}  // namespace rsim::embodiments
