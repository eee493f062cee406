// The WidowX's put_on_towel task (Bridge): six joints and a normalised gripper, a reset that
// never starts on the towel, the reward stages on hand-made states, and the expert's end state
// (SimplerEnv scores success at the end). The expert's success over the README's seeds and the
// reset's determinism are checked for every task (experts_test.cc, tasks_test.cc).

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdint>
#include <string>
#include <vector>

#include "core/error.h"
#include "manifest/compatibility.h"

#include "tests/task_fixture.h"

namespace rsim::embodiments {
namespace {

struct PutOnTowel : testing::TaskFixture {
  PutOnTowel()
      : TaskFixture("widowx", "put_on_towel"),
        spoon(Adr("spoon_joint")),
        towel(Adr("towel_joint")) {}
  int Adr(const char* joint) const { return model->jnt_qposadr[Id(mjOBJ_JOINT, joint)]; }
  int spoon, towel;  // qpos addresses of the free joints
};

TEST(WidowxPutOnTowelTest, LayoutIsSixJointsPlusANormalisedGripper) {
  const PutOnTowel f;
  EXPECT_EQ(f.model->nq, 22);  // 6 joints, 2 fingers, spoon and towel free joints
  EXPECT_EQ(f.model->nu, 7);
  EXPECT_EQ(f.substeps, 100);  // 5 Hz at 0.002 s
  EXPECT_EQ(f.task->max_reward(), 4);
  ASSERT_EQ(f.actions.dim(), 7u);
  for (std::size_t i = 0; i < 6; ++i) EXPECT_FALSE(f.actions.dofs()[i].is_gripper);
  const sim::DofMap& gripper = f.actions.dofs()[6];
  EXPECT_TRUE(gripper.is_gripper);
  EXPECT_DOUBLE_EQ(gripper.scale * 0 + gripper.offset, 0.015);  // closed
  EXPECT_DOUBLE_EQ(gripper.scale * 1 + gripper.offset, 0.037);  // open
}

TEST(WidowxPutOnTowelTest, ResetNeverStartsOnTheTowel) {
  const PutOnTowel f;
  for (std::uint64_t seed = 0; seed < 20; ++seed) {
    const sim::DataPtr a = f.Reset(seed);
    EXPECT_GE(a->qpos[f.spoon + 1], 0.06);
    EXPECT_LE(a->qpos[f.towel + 1], -0.08);
    EXPECT_EQ(f.task->Reward(*f.model, *a), 0) << "seed " << seed;
  }
}

TEST(WidowxPutOnTowelTest, RewardStagesOnHandMadeStates) {
  const PutOnTowel f;
  const sim::DataPtr data = f.Reset(3);
  auto put_spoon = [&](double dx, double dy, double dz) {
    data->qpos[f.spoon + 0] = data->qpos[f.towel + 0] + dx;
    data->qpos[f.spoon + 1] = data->qpos[f.towel + 1] + dy;
    data->qpos[f.spoon + 2] = 0.004 + 0.008 + dz;  // towel top + spoon half-height + dz
    mju_zero(data->qvel, f.model->nv);
    mj_forward(f.model.get(), data.get());
  };
  // Dropped from 1 mm onto the towel near its centre and left to settle: released on the towel.
  put_spoon(0.02, -0.01, 0.001);
  for (int i = 0; i < 250; ++i) mj_step(f.model.get(), data.get());
  EXPECT_EQ(f.task->Reward(*f.model, *data), 4);
  EXPECT_TRUE(f.task->IsSuccess(f.task->Reward(*f.model, *data)));
  // 5 cm above the towel (falling, no contact): not on the towel.
  put_spoon(0.0, 0.0, 0.05);
  EXPECT_EQ(f.task->Reward(*f.model, *data), 0);
  // Centre just beyond the towel's edge (a 0.15 m square), resting on the table: 0.
  put_spoon(0.0, 0.0, 0.0);
  data->qpos[f.spoon + 0] = data->qpos[f.towel + 0] + 0.12;
  data->qpos[f.spoon + 2] = 0.008;
  mj_forward(f.model.get(), data.get());
  for (int i = 0; i < 100; ++i) mj_step(f.model.get(), data.get());
  EXPECT_EQ(f.task->Reward(*f.model, *data), 0);
}

// SimplerEnv scores the spoon where the episode ends: the expert leaves it there.
TEST(WidowxPutOnTowelTest, ExpertLeavesTheSpoonOnTheTowelAtTheEnd) {
  const PutOnTowel f;
  auto expert = f.Expert();
  for (std::uint64_t seed : {1000, 1001, 1002}) {
    const eval::EpisodeResult r = f.Run(*expert, seed);
    EXPECT_TRUE(r.success) << "seed " << seed << ": best stage " << r.max_reward;
    EXPECT_TRUE(r.success_at_end) << "seed " << seed;
    EXPECT_EQ(r.clamped_values, 0) << "seed " << seed;
  }
}

TEST(WidowxPutOnTowelTest, ExpertNeedsTheGripperGroupBound) {
  const PutOnTowel f;
  // Bound to the arm group alone (a joint_position-only skill): refused.
  const manifest::ActuatorBinding arm{0, 1, 6, "action", 0};
  const sim::ActionMap arm_only = sim::ActionMap::Build(*f.model, f.robot.robot, {arm});
  EXPECT_THROW(f.registration.expert.create({*f.model, f.spec, arm_only}), Error);
}

}  // namespace
}  // namespace rsim::embodiments
