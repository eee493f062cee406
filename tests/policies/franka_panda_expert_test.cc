// The Franka Panda's pick_place task and its scripted expert: the expert succeeds on fixed
// seeds, the reward stages are right on hand-made states, and the reset is deterministic per
// seed and differs across seeds.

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
      : spec(sim::LoadTaskSpec(std::string(RSIM_SOURCE_DIR) +
                               "/scenes/franka_panda/pick_place/task.yaml")),
        model(sim::LoadModel(spec.scene_xml)),
        robot(manifest::LoadRobot(spec.robot_file)),
        actions(sim::ActionMap::BuildAll(*model, robot.robot)),
        task(sim::FindTask(spec.embodiment, spec.name).create(spec, *model)),
        substeps(spec.Substeps(*model)) {}

  int Joint(const char* name) const { return mj_name2id(model.get(), mjOBJ_JOINT, name); }

  sim::TaskSpec spec;
  sim::ModelPtr model;
  manifest::LoadedRobot robot;
  sim::ActionMap actions;
  std::unique_ptr<sim::Task> task;
  int substeps;
};

// One episode of `policy`; returns whether any step succeeded and the best reward.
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

TEST(FrankaPickPlaceTest, ResetIsDeterministicPerSeedAndDiffersAcrossSeeds) {
  const Fixture f;
  sim::DataPtr a(mj_makeData(f.model.get())), b(mj_makeData(f.model.get()));
  f.task->Reset(*f.model, *a, 5);
  mj_step(f.model.get(), a.get());  // dirty it
  f.task->Reset(*f.model, *a, 5);
  f.task->Reset(*f.model, *b, 5);
  const std::vector<double> qa(a->qpos, a->qpos + f.model->nq);
  EXPECT_EQ(qa, std::vector<double>(b->qpos, b->qpos + f.model->nq));
  f.task->Reset(*f.model, *b, 6);
  EXPECT_NE(qa, std::vector<double>(b->qpos, b->qpos + f.model->nq));
  // Within the task's ranges, and the reset state scores 0.
  const int cube = f.model->jnt_qposadr[f.Joint("cube_joint")];
  EXPECT_GE(a->qpos[cube], 0.42);
  EXPECT_LE(a->qpos[cube], 0.6);
  EXPECT_EQ(f.task->Reward(*f.model, *a), 0);
}

TEST(FrankaPickPlaceTest, RewardOnHandMadeStates) {
  const Fixture f;
  sim::DataPtr data(mj_makeData(f.model.get()));
  f.task->Reset(*f.model, *data, 1);
  const int cube = f.model->jnt_qposadr[f.Joint("cube_joint")];
  const int basket = f.model->jnt_qposadr[f.Joint("basket_joint")];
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

TEST(FrankaPickPlaceTest, ExpertSucceedsOnFixedSeeds) {
  const Fixture f;
  const PolicyContext context{*f.model, f.spec, f.actions};
  auto expert = FindPolicy("scripted", f.spec.name).create(context);
  for (std::uint64_t seed : {1, 2, 3}) {
    const auto [success, best] = RunEpisode(f, *expert, seed);
    EXPECT_TRUE(success) << "seed " << seed << ": best stage " << best;
  }
}

TEST(FrankaPickPlaceTest, ExpertNeedsTheGripperAndThePrivilegedState) {
  const Fixture f;
  const PolicyContext context{*f.model, f.spec, f.actions};
  auto expert = FindPolicy("scripted_pick_place", f.spec.name).create(context);
  expert->Reset(0);
  std::vector<double> state(f.actions.dim());
  ActionChunk chunk;
  EXPECT_THROW(expert->Act(Observation{0, state, {}, nullptr}, chunk), Error);
  // Bound without the gripper group (as a joint_position-only skill binds it): refused.
  const manifest::ActuatorBinding arm{0, 1, 7, "action", 0};
  const sim::ActionMap arm_only = sim::ActionMap::Build(*f.model, f.robot.robot, {arm});
  const PolicyContext no_gripper{*f.model, f.spec, arm_only};
  EXPECT_THROW(FindPolicy("scripted", f.spec.name).create(no_gripper), Error);
}

}  // namespace
}  // namespace rsim::policies
