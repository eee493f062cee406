// PushT: the task's reward and success on hand-made states, the seeded reset, and the scripted
// expert on fixed seeds (rsim's own rollout loop in miniature: Act, apply, physics, reward).

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "manifest/robot_description.h"
#include "policies/policy.h"
#include "sim/action_map.h"
#include "sim/mujoco_ptr.h"
#include "sim/scene.h"
#include "sim/task.h"
#include "sim/tasks/pusht/coverage.h"
#include "sim/tasks/pusht/pusht_tasks.h"

namespace rsim::policies {
namespace {

namespace pusht = sim::tasks::pusht;

struct Fixture {
  Fixture()
      : spec(sim::LoadTaskSpec(std::string(RSIM_SOURCE_DIR) + "/scenes/pusht/push_t/task.yaml")),
        model(sim::LoadModel(spec.scene_xml)),
        robot(manifest::LoadRobot(spec.robot_file)),
        actions(sim::ActionMap::BuildAll(*model, robot.robot)),
        task(sim::FindTask(spec.embodiment, spec.name).create(spec, *model)),
        layout(*model, spec.scene_xml.string()),
        substeps(spec.Substeps(*model)) {}

  sim::TaskSpec spec;
  sim::ModelPtr model;
  manifest::LoadedRobot robot;
  sim::ActionMap actions;
  std::unique_ptr<sim::Task> task;
  sim::tasks::PushtLayout layout;
  int substeps;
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
  sim::DataPtr data(mj_makeData(f.model.get()));
  f.task->Reset(*f.model, *data, 7);
  // On the goal: coverage 1, a success.
  f.layout.SetBlock(*data, f.layout.goal());
  mj_forward(f.model.get(), data.get());
  EXPECT_NEAR(f.task->Reward(*f.model, *data), 1.0, 1e-9);
  EXPECT_TRUE(f.task->IsSuccess(f.task->Reward(*f.model, *data)));
  // The pose read back from the joints is the pose written, and the body frame agrees.
  const pusht::Pose2 back = f.layout.Block(*data);
  EXPECT_NEAR(back.x, 256, 1e-9);
  EXPECT_NEAR(back.y, 256, 1e-9);
  EXPECT_NEAR(back.theta, M_PI / 4, 1e-9);
  const int body = mj_name2id(f.model.get(), mjOBJ_BODY, "block");
  EXPECT_NEAR(data->xpos[3 * body] * 1000, 256, 1e-6);
  EXPECT_NEAR(512 - data->xpos[3 * body + 1] * 1000, 256, 1e-6);
  // Along the goal T's stem by the bar's width: 3/7 (see pusht_coverage_test).
  const pusht::Pose2 g = f.layout.goal();
  const pusht::Point2 shifted = pusht::Transform(g, {0, 30});
  f.layout.SetBlock(*data, {shifted.x, shifted.y, g.theta});
  EXPECT_NEAR(f.task->Reward(*f.model, *data), 3.0 / 7.0, 1e-9);
  EXPECT_FALSE(f.task->IsSuccess(f.task->Reward(*f.model, *data)));
  // Two units across the stem (the T's own x): 2 x 30 of the bar and 2 x 90 of the stem are
  // lost, 1 - 240 / 6300 = 0.962, a success.
  const pusht::Point2 near = pusht::Transform(g, {2, 0});
  f.layout.SetBlock(*data, {near.x, near.y, g.theta});
  EXPECT_NEAR(f.task->Reward(*f.model, *data), 1.0 - 240.0 / 6300.0, 1e-9);
  EXPECT_TRUE(f.task->IsSuccess(f.task->Reward(*f.model, *data)));
  // Far away: 0.
  f.layout.SetBlock(*data, {120, 400, 0});
  EXPECT_EQ(f.task->Reward(*f.model, *data), 0.0);
}

TEST(PushtTaskTest, ResetIsDeterministicPerSeedAndDiffersAcrossSeeds) {
  const Fixture& f = F();
  sim::DataPtr a(mj_makeData(f.model.get())), b(mj_makeData(f.model.get()));
  f.task->Reset(*f.model, *a, 1234);
  f.task->Reset(*f.model, *b, 1234);
  for (int i = 0; i < f.model->nq; ++i) EXPECT_EQ(a->qpos[i], b->qpos[i]);
  for (int i = 0; i < f.model->nu; ++i) EXPECT_EQ(a->ctrl[i], b->ctrl[i]);
  f.task->Reset(*f.model, *b, 1235);
  bool differs = false;
  for (int i = 0; i < f.model->nq; ++i) differs = differs || a->qpos[i] != b->qpos[i];
  EXPECT_TRUE(differs);
  // Draws within gym-pusht's ranges, integers in PushT units; the pusher starts off the block
  // and its servos hold it there.
  for (std::uint64_t seed = 0; seed < 50; ++seed) {
    f.task->Reset(*f.model, *a, seed);
    const pusht::Point2 p = f.layout.Pusher(*a);
    const pusht::Pose2 t = f.layout.Block(*a);
    EXPECT_GE(p.x, 50 - 1e-9);
    EXPECT_LT(p.x, 450);
    EXPECT_GE(t.y, 100 - 1e-9);
    EXPECT_LT(t.y, 400);
    EXPECT_NEAR(t.x, std::round(t.x), 1e-6);
    EXPECT_GE(pusht::DistanceToTee(t, p), 17 - 1e-6);
    std::vector<double> state(2);
    f.actions.ReadState(*a, state);
    EXPECT_NEAR(state[0], p.x, 1e-9);
    EXPECT_NEAR(state[1], p.y, 1e-9);
  }
}

struct Episode {
  bool success = false;
  double max_coverage = 0;
  int steps = 0;
};

Episode RunEpisode(const Fixture& f, Policy& policy, std::uint64_t seed) {
  sim::DataPtr data(mj_makeData(f.model.get()));
  f.task->Reset(*f.model, *data, seed);
  policy.Reset(seed);
  std::vector<double> state(f.actions.dim());
  ActionChunk chunk;
  Episode out;
  for (int step = 0; step < f.spec.episode_steps; ++step) {
    f.actions.ReadState(*data, state);
    policy.Act({step, state, {}, data.get()}, chunk);
    f.actions.Apply(chunk.Row(0), *data);
    for (int s = 0; s < f.substeps; ++s) mj_step(f.model.get(), data.get());
    const double reward = f.task->Reward(*f.model, *data);
    out.max_coverage = std::max(out.max_coverage, reward);
    out.steps = step + 1;
    if (f.task->IsSuccess(reward)) {
      out.success = true;
      break;
    }
  }
  return out;
}

TEST(PushtExpertTest, SucceedsOnFixedSeeds) {
  const Fixture& f = F();
  const PolicyContext context{*f.model, f.spec, f.actions};
  auto expert = FindPolicy("scripted", "push_t").create(context);
  for (std::uint64_t seed : {1000u, 1001u, 1002u}) {
    const Episode e = RunEpisode(f, *expert, seed);
    EXPECT_TRUE(e.success) << "seed " << seed << ": max coverage " << e.max_coverage;
  }
}

TEST(PushtExpertTest, RefusesAnObservationWithoutPrivilegedState) {
  const Fixture& f = F();
  const PolicyContext context{*f.model, f.spec, f.actions};
  auto expert = FindPolicy("scripted_push_t", "push_t").create(context);
  expert->Reset(0);
  std::vector<double> state(2);
  ActionChunk chunk;
  EXPECT_THROW(expert->Act({0, state, {}, nullptr}, chunk), Error);
}

}  // namespace
}  // namespace rsim::policies
