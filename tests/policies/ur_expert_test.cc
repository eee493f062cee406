// push_to_target on the UR5e and the UR10e (one task class, one expert): the expert succeeds on
// fixed seeds, the reward and success are right on hand-made states, and the reset is
// deterministic per seed and differs across seeds.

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

namespace rsim::policies {
namespace {

struct Fixture {
  explicit Fixture(const std::string& embodiment)
      : spec(sim::LoadTaskSpec(std::string(RSIM_SOURCE_DIR) + "/scenes/" + embodiment +
                               "/push_to_target/task.yaml")),
        model(sim::LoadModel(spec.scene_xml)),
        robot(manifest::LoadRobot(spec.robot_file)),
        actions(sim::ActionMap::BuildAll(*model, robot.robot)),
        task(sim::FindTask(spec.embodiment, spec.name).create(spec, *model)),
        substeps(spec.Substeps(*model)),
        data(mj_makeData(model.get())) {}

  // Runs one episode of `policy`; returns whether any step succeeded.
  bool Run(Policy& policy, std::uint64_t seed, double* best = nullptr) {
    task->Reset(*model, *data, seed);
    policy.Reset(seed);
    std::vector<double> state(actions.dim());
    ActionChunk chunk;
    double max_reward = 0;
    bool success = false;
    for (int step = 0; step < spec.episode_steps && !success; ++step) {
      actions.ReadState(*data, state);
      policy.Act({step, state, {}, data.get()}, chunk);
      actions.Apply(chunk.Row(0), *data);
      for (int s = 0; s < substeps; ++s) mj_step(model.get(), data.get());
      const double reward = task->Reward(*model, *data);
      max_reward = std::max(max_reward, reward);
      success = task->IsSuccess(reward);
    }
    if (best != nullptr) *best = max_reward;
    return success;
  }

  int BlockAdr() const {
    return model->jnt_qposadr[mj_name2id(model.get(), mjOBJ_JOINT, "block_joint")];
  }
  int GoalMocap() const { return model->body_mocapid[mj_name2id(model.get(), mjOBJ_BODY, "goal")]; }

  sim::TaskSpec spec;
  sim::ModelPtr model;
  manifest::LoadedRobot robot;
  sim::ActionMap actions;
  std::unique_ptr<sim::Task> task;
  int substeps;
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

TEST_P(UrPushTest, ExpertSucceeds) {
  Fixture f(GetParam());
  auto policy = FindPolicy("scripted", f.spec.name).create({*f.model, f.spec, f.actions});
  for (std::uint64_t seed : {1, 2, 3}) {
    double best = 0;
    EXPECT_TRUE(f.Run(*policy, seed, &best)) << GetParam() << " seed " << seed << ": best " << best;
  }
}

TEST_P(UrPushTest, HoldFails) {
  Fixture f(GetParam());
  auto policy = FindPolicy("hold", f.spec.name).create({*f.model, f.spec, f.actions});
  EXPECT_FALSE(f.Run(*policy, 1));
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

TEST_P(UrPushTest, ResetIsDeterministicPerSeedAndDiffersAcrossSeeds) {
  Fixture f(GetParam());
  auto snapshot = [&](std::uint64_t seed) {
    f.task->Reset(*f.model, *f.data, seed);
    std::vector<double> s(f.data->qpos, f.data->qpos + f.model->nq);
    s.insert(s.end(), f.data->mocap_pos, f.data->mocap_pos + 3 * f.model->nmocap);
    return s;
  };
  EXPECT_EQ(snapshot(5), snapshot(5));
  EXPECT_NE(snapshot(5), snapshot(6));
  const std::vector<double> a = snapshot(5), b = snapshot(6);
  const int adr = f.BlockAdr();
  EXPECT_NE(a[adr], b[adr]);
  EXPECT_NE(a[f.model->nq], b[f.model->nq]);  // the goal moves too
}

INSTANTIATE_TEST_SUITE_P(Arms, UrPushTest, ::testing::Values("ur5e", "ur10e"));

}  // namespace
}  // namespace rsim::policies
