// pick_can on the Google Robot: the expert succeeds on fixed seeds, the reward stages and success
// are right on hand-made states, and the reset is deterministic per seed and differs across seeds.

#include <gtest/gtest.h>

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
  Fixture()
      : spec(sim::LoadTaskSpec(std::string(RSIM_SOURCE_DIR) +
                               "/scenes/google_robot/pick_can/task.yaml")),
        model(sim::LoadModel(spec.scene_xml)),
        robot(manifest::LoadRobot(spec.robot_file)),
        actions(sim::ActionMap::BuildAll(*model, robot.robot)),
        task(sim::FindTask(spec.embodiment, spec.name).create(spec, *model)),
        substeps(spec.Substeps(*model)),
        data(mj_makeData(model.get())) {}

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

  sim::TaskSpec spec;
  sim::ModelPtr model;
  manifest::LoadedRobot robot;
  sim::ActionMap actions;
  std::unique_ptr<sim::Task> task;
  int substeps;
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

TEST(GoogleRobotPickCanTest, ExpertSucceeds) {
  Fixture f;
  auto policy = FindPolicy("scripted", f.spec.name).create({*f.model, f.spec, f.actions});
  for (std::uint64_t seed : {1, 2, 3}) {
    double best = 0;
    EXPECT_TRUE(f.Run(*policy, seed, &best)) << "seed " << seed << ": best " << best;
  }
}

TEST(GoogleRobotPickCanTest, HoldFails) {
  Fixture f;
  auto policy = FindPolicy("hold", f.spec.name).create({*f.model, f.spec, f.actions});
  double best = 0;
  EXPECT_FALSE(f.Run(*policy, 1, &best));
  EXPECT_EQ(best, 0);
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

TEST(GoogleRobotPickCanTest, ResetIsDeterministicPerSeedAndDiffersAcrossSeeds) {
  Fixture f;
  auto snapshot = [&](std::uint64_t seed) {
    f.task->Reset(*f.model, *f.data, seed);
    return std::vector<double>(f.data->qpos, f.data->qpos + f.model->nq);
  };
  EXPECT_EQ(snapshot(11), snapshot(11));
  EXPECT_NE(snapshot(11), snapshot(12));
}

}  // namespace
}  // namespace rsim::policies
