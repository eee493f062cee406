// PushT on rsim's planar scene: the scene facts, the reward (the exact coverage) on hand-made
// states, and a reset that draws like gym-pusht and holds the pusher where it starts. The
// expert's success and the reset's determinism are checked for every task (experts_test.cc,
// tasks_test.cc); the coverage geometry in pusht_coverage_test.cc.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "embodiments/pusht/pusht.h"
#include "tests/task_fixture.h"

namespace rsim::embodiments::pusht {
namespace {

struct Fixture : testing::TaskFixture {
  Fixture() : TaskFixture("pusht", "push_t"), layout(*model, spec.scene_xml.string()) {}
  PushtLayout layout;
};

const Fixture& F() {
  static const Fixture f;
  return f;
}

TEST(PushtTaskTest, SceneFacts) {
  const Fixture& f = F();
  EXPECT_EQ(f.model->nq, 5);
  EXPECT_EQ(f.model->nu, 2);
  EXPECT_EQ(f.substeps, 10);
  EXPECT_EQ(f.spec.episode_steps, 300);
  EXPECT_EQ(f.actions.dim(), 2u);
  EXPECT_NEAR(f.layout.goal().x, 256, 1e-9);
  EXPECT_NEAR(f.layout.goal().y, 256, 1e-9);
  EXPECT_NEAR(f.layout.goal().theta, M_PI / 4, 1e-9);
  EXPECT_DOUBLE_EQ(f.task->max_reward(), 1.0);
  EXPECT_DOUBLE_EQ(f.task->SuccessThreshold(), 0.95);
}

TEST(PushtTaskTest, RewardIsTheCoverageOnHandMadeStates) {
  const Fixture& f = F();
  const sim::DataPtr data = f.Reset(7);
  // On the goal: coverage 1, a success.
  f.layout.SetBlock(*data, f.layout.goal());
  mj_forward(f.model.get(), data.get());
  EXPECT_NEAR(f.task->Reward(*f.model, *data), 1.0, 1e-9);
  EXPECT_TRUE(f.task->IsSuccess(f.task->Reward(*f.model, *data)));
  // The pose read back from the joints is the pose written, and the body frame agrees.
  const Pose2 back = f.layout.Block(*data);
  EXPECT_NEAR(back.x, 256, 1e-9);
  EXPECT_NEAR(back.y, 256, 1e-9);
  EXPECT_NEAR(back.theta, M_PI / 4, 1e-9);
  const int body = mj_name2id(f.model.get(), mjOBJ_BODY, "block");
  EXPECT_NEAR(data->xpos[3 * body] * 1000, 256, 1e-6);
  EXPECT_NEAR(512 - data->xpos[3 * body + 1] * 1000, 256, 1e-6);
  // Along the goal T's stem by the bar's width: 3/7 (see pusht_coverage_test).
  const Pose2 g = f.layout.goal();
  const Point2 shifted = Transform(g, {0, 30});
  f.layout.SetBlock(*data, {shifted.x, shifted.y, g.theta});
  EXPECT_NEAR(f.task->Reward(*f.model, *data), 3.0 / 7.0, 1e-9);
  EXPECT_FALSE(f.task->IsSuccess(f.task->Reward(*f.model, *data)));
  // Two units across the stem (the T's own x): 2 x 30 of the bar and 2 x 90 of the stem are
  // lost, 1 - 240 / 6300 = 0.962, a success.
  const Point2 near = Transform(g, {2, 0});
  f.layout.SetBlock(*data, {near.x, near.y, g.theta});
  EXPECT_NEAR(f.task->Reward(*f.model, *data), 1.0 - 240.0 / 6300.0, 1e-9);
  EXPECT_TRUE(f.task->IsSuccess(f.task->Reward(*f.model, *data)));
  // Far away: 0.
  f.layout.SetBlock(*data, {120, 400, 0});
  EXPECT_EQ(f.task->Reward(*f.model, *data), 0.0);
}

TEST(PushtTaskTest, ResetDrawsLikeGymPushtAndHoldsThePusher) {
  const Fixture& f = F();
  sim::DataPtr a(mj_makeData(f.model.get()));
  // Draws within gym-pusht's ranges, integers in PushT units; the pusher starts off the block
  // and its servos hold it there.
  for (std::uint64_t seed = 0; seed < 50; ++seed) {
    f.task->Reset(*f.model, *a, seed);
    const Point2 p = f.layout.Pusher(*a);
    const Pose2 t = f.layout.Block(*a);
    EXPECT_GE(p.x, 50 - 1e-9);
    EXPECT_LT(p.x, 450);
    EXPECT_GE(t.y, 100 - 1e-9);
    EXPECT_LT(t.y, 400);
    EXPECT_NEAR(t.x, std::round(t.x), 1e-6);
    EXPECT_GE(DistanceToTee(t, p), 17 - 1e-6);
    std::vector<double> state(2);
    f.actions.ReadState(*a, state);
    EXPECT_NEAR(state[0], p.x, 1e-9);
    EXPECT_NEAR(state[1], p.y, 1e-9);
  }
}

}  // namespace
}  // namespace rsim::embodiments::pusht
