// SimplerEnv's pick coke can on rsim's Google Robot: the model facts and the normalised gripper,
// and the reward stages on hand-made states. The expert's success, the hold baseline's failure and
// the reset's determinism are checked for every task (tests/embodiments/experts_test.cc,
// tasks_test.cc).

#include <gtest/gtest.h>

#include <cstdint>
#include <string>
#include <vector>

#include "tests/task_fixture.h"

namespace rsim::embodiments {
namespace {

struct Fixture : testing::TaskFixture {
  Fixture() : TaskFixture("google_robot", "pick_can"), data(Reset(0)) {}
  sim::DataPtr data;
};

TEST(GoogleRobotPickCanTest, ModelFacts) {
  Fixture f;
  EXPECT_EQ(f.model->nq, 16);  // 7 arm + 2 fingers + can free joint
  EXPECT_EQ(f.model->nu, 8);
  EXPECT_EQ(f.actions.dim(), 8u);
  EXPECT_EQ(f.substeps, 80);  // 3 Hz at 1/240 s
  for (int i = 0; i < 7; ++i) EXPECT_EQ(f.model->actuator_group[i], 1);
  EXPECT_EQ(f.model->actuator_group[7], 2);
  // The normalised gripper: 1 open (0.01 rad), 0 closed (1.3 rad).
  EXPECT_NEAR(f.actions.dofs()[7].scale * 1 + f.actions.dofs()[7].offset, 0.01, 1e-9);
  EXPECT_NEAR(f.actions.dofs()[7].offset, 1.3, 1e-9);
}

TEST(GoogleRobotPickCanTest, RewardStagesOnHandMadeStates) {
  Fixture f;
  f.task->Reset(*f.model, *f.data, 3);
  EXPECT_EQ(f.task->Reward(*f.model, *f.data), 0);  // resting on the table, untouched
  // Lift the can 8 cm with nothing holding it: off the table but no fingers, still 0.
  const int adr = f.model->jnt_qposadr[mj_name2id(f.model.get(), mjOBJ_JOINT, "can_joint")];
  f.data->qpos[adr + 2] += 0.08;
  mj_forward(f.model.get(), f.data.get());
  EXPECT_EQ(f.task->Reward(*f.model, *f.data), 0);
  EXPECT_FALSE(f.task->IsSuccess(f.task->Reward(*f.model, *f.data)));
}

}  // namespace
}  // namespace rsim::embodiments
