// The Sawyer's push task and its scripted expert: the expert succeeds on fixed seeds, the
// reward is right on hand-made states, and the reset is deterministic per seed and differs
// across seeds.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "manifest/error.h"
#include "manifest/robot_description.h"
#include "policies/policy.h"
#include "sim/action_map.h"
#include "sim/mujoco_ptr.h"
#include "sim/scene.h"
#include "sim/task.h"

namespace rsim::policies {
namespace {

struct Fixture {
  Fixture()
      : spec(sim::LoadTaskSpec(std::string(RSIM_SOURCE_DIR) + "/scenes/sawyer/push/task.yaml")),
        model(sim::LoadModel(spec.scene_xml)),
        robot(manifest::LoadRobot(spec.robot_file)),
        actions(sim::ActionMap::BuildAll(*model, robot.robot)),
        task(sim::FindTask(spec.embodiment, spec.name).create(spec, *model)),
        substeps(spec.Substeps(*model)) {}

  int PuckQpos() const {
    return model->jnt_qposadr[mj_name2id(model.get(), mjOBJ_JOINT, "puck_joint")];
  }
  int GoalMocap() const { return model->body_mocapid[mj_name2id(model.get(), mjOBJ_BODY, "goal")]; }

  sim::TaskSpec spec;
  sim::ModelPtr model;
  manifest::LoadedRobot robot;
  sim::ActionMap actions;
  std::unique_ptr<sim::Task> task;
  int substeps;
};

std::pair<bool, double> RunEpisode(const Fixture& f, Policy& policy, std::uint64_t seed) {
  sim::DataPtr data(mj_makeData(f.model.get()));
  f.task->Reset(*f.model, *data, seed);
  policy.Reset(seed);
  std::vector<double> state(f.actions.dim());
  ActionChunk chunk;
  bool success = false;
  double best = 0;
  for (int step = 0; step < f.spec.episode_steps && !success; ++step) {
    f.actions.ReadState(*data, state);
    policy.Act(Observation{step, state, {}, data.get()}, chunk);
    f.actions.Apply(chunk.Row(0), *data);
    for (int s = 0; s < f.substeps; ++s) mj_step(f.model.get(), data.get());
    const double reward = f.task->Reward(*f.model, *data);
    best = std::max(best, reward);
    success = f.task->IsSuccess(reward);
  }
  return {success, best};
}

TEST(SawyerPushTest, ModelAndActionLayout) {
  const Fixture f;
  EXPECT_EQ(f.model->nq, 14);  // arm 7, puck 7
  EXPECT_EQ(f.model->nu, 7);
  EXPECT_EQ(f.actions.dim(), 7u);
  EXPECT_EQ(f.spec.Substeps(*f.model), 5);  // 0.0025 s x 5 = 80 Hz
  EXPECT_EQ(f.spec.episode_steps, 500);
}

TEST(SawyerPushTest, ResetIsDeterministicPerSeedAndDiffersAcrossSeeds) {
  const Fixture f;
  sim::DataPtr a(mj_makeData(f.model.get())), b(mj_makeData(f.model.get()));
  f.task->Reset(*f.model, *a, 9);
  f.task->Reset(*f.model, *b, 9);
  const std::vector<double> qa(a->qpos, a->qpos + f.model->nq);
  const std::vector<double> ga(a->mocap_pos, a->mocap_pos + 3 * f.model->nmocap);
  EXPECT_EQ(qa, std::vector<double>(b->qpos, b->qpos + f.model->nq));
  EXPECT_EQ(ga, std::vector<double>(b->mocap_pos, b->mocap_pos + 3 * f.model->nmocap));
  f.task->Reset(*f.model, *b, 10);
  EXPECT_NE(qa, std::vector<double>(b->qpos, b->qpos + f.model->nq));
  EXPECT_NE(ga, std::vector<double>(b->mocap_pos, b->mocap_pos + 3 * f.model->nmocap));
  const double* goal = a->mocap_pos + 3 * f.GoalMocap();
  EXPECT_GE(goal[1], 0.8);
  EXPECT_LE(goal[1], 0.9);
  // The reset never starts on the goal (the ranges are 10 cm apart in y).
  EXPECT_LT(f.task->Reward(*f.model, *a), 1.0);
}

TEST(SawyerPushTest, RewardOnHandMadeStates) {
  const Fixture f;
  sim::DataPtr data(mj_makeData(f.model.get()));
  f.task->Reset(*f.model, *data, 3);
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

TEST(SawyerPushTest, ExpertSucceedsOnFixedSeeds) {
  const Fixture f;
  const PolicyContext context{*f.model, f.spec, f.actions};
  auto expert = FindPolicy("scripted", f.spec.name).create(context);
  for (std::uint64_t seed : {1, 2, 3}) {
    const auto [success, best] = RunEpisode(f, *expert, seed);
    EXPECT_TRUE(success) << "seed " << seed << ": best reward " << best;
  }
}

TEST(SawyerPushTest, ExpertNeedsThePrivilegedState) {
  const Fixture f;
  const PolicyContext context{*f.model, f.spec, f.actions};
  auto expert = FindPolicy("scripted_push", f.spec.name).create(context);
  expert->Reset(0);
  std::vector<double> state(f.actions.dim());
  ActionChunk chunk;
  EXPECT_THROW(expert->Act(Observation{0, state, {}, nullptr}, chunk), Error);
}

}  // namespace
}  // namespace rsim::policies
