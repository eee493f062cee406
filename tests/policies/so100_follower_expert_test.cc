// SO-100 pick_lift: the task's layout, reset and reward stages on hand-made states, and the
// scripted expert on fixed seeds.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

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

struct PickLift {
  PickLift()
      : spec(sim::LoadTaskSpec(std::string(RSIM_SOURCE_DIR) +
                               "/scenes/so100_follower/pick_lift/task.yaml")),
        model(sim::LoadModel(spec.scene_xml)),
        robot(manifest::LoadRobot(spec.robot_file)),
        actions(sim::ActionMap::BuildAll(*model, robot.robot)),
        task(sim::FindTask(spec.embodiment, spec.name).create(spec, *model)),
        substeps(spec.Substeps(*model)),
        cube(model->jnt_qposadr[mj_name2id(model.get(), mjOBJ_JOINT, "cube_joint")]) {}

  std::vector<double> Qpos(const mjData& d) const { return {d.qpos, d.qpos + model->nq}; }

  sim::TaskSpec spec;
  sim::ModelPtr model;
  manifest::LoadedRobot robot;
  sim::ActionMap actions;
  std::unique_ptr<sim::Task> task;
  int substeps;
  int cube;  // qpos address of the cube's free joint
};

// Runs `policy` for the task's horizon; returns the best reward and whether a step succeeded.
std::pair<double, bool> Rollout(const PickLift& f, Policy& policy, std::uint64_t seed) {
  sim::DataPtr data(mj_makeData(f.model.get()));
  f.task->Reset(*f.model, *data, seed);
  policy.Reset(seed);
  std::vector<double> state(f.actions.dim());
  ActionChunk chunk;
  double best = 0;
  bool success = false;
  for (int step = 0; step < f.spec.episode_steps; ++step) {
    f.actions.ReadState(*data, state);
    policy.Act(Observation{step, state, {}, data.get()}, chunk);
    EXPECT_EQ(f.actions.Apply(chunk.Row(0), *data), 0) << "step " << step;
    for (int s = 0; s < f.substeps; ++s) mj_step(f.model.get(), data.get());
    const double reward = f.task->Reward(*f.model, *data);
    best = std::max(best, reward);
    success = success || f.task->IsSuccess(reward);
  }
  for (int w = 0; w < mjNWARNING; ++w) EXPECT_EQ(data->warning[w].number, 0) << "warning " << w;
  return {best, success};
}

TEST(So100PickLiftTest, LayoutIsLeRobotsSixJointAction) {
  const PickLift f;
  EXPECT_EQ(f.model->nq, 13);  // 6 joints + the cube's free joint
  EXPECT_EQ(f.model->nu, 6);
  EXPECT_EQ(f.substeps, 20);  // 30 Hz at 1/600 s
  EXPECT_EQ(f.task->max_reward(), 4);
  const std::vector<std::string> order = {"shoulder_pan", "shoulder_lift", "elbow_flex",
                                          "wrist_flex",   "wrist_roll",    "gripper"};
  ASSERT_EQ(f.actions.dim(), order.size());
  for (std::size_t i = 0; i < order.size(); ++i) {
    EXPECT_EQ(f.actions.dofs()[i].joint, order[i]);
    EXPECT_EQ(f.actions.dofs()[i].scale, 1.0);  // joint angles, the jaw included
    EXPECT_FALSE(f.actions.dofs()[i].is_gripper);
  }
}

TEST(So100PickLiftTest, ResetDependsOnlyOnTheSeed) {
  const PickLift f;
  sim::DataPtr a(mj_makeData(f.model.get())), b(mj_makeData(f.model.get()));
  f.task->Reset(*f.model, *a, 42);
  for (int i = 0; i < 50; ++i) mj_step(f.model.get(), a.get());
  f.task->Reset(*f.model, *a, 42);
  f.task->Reset(*f.model, *b, 42);
  EXPECT_EQ(f.Qpos(*a), f.Qpos(*b));
  f.task->Reset(*f.model, *b, 43);
  EXPECT_NE(f.Qpos(*a), f.Qpos(*b));
  for (std::uint64_t seed = 0; seed < 20; ++seed) {
    f.task->Reset(*f.model, *a, seed);
    EXPECT_GE(a->qpos[f.cube + 0], -0.08);
    EXPECT_LE(a->qpos[f.cube + 0], 0.08);
    EXPECT_GE(a->qpos[f.cube + 1], -0.25);
    EXPECT_LE(a->qpos[f.cube + 1], -0.16);
    EXPECT_EQ(f.task->Reward(*f.model, *a), 0) << "seed " << seed;
  }
}

TEST(So100PickLiftTest, RewardStagesOnHandMadeStates) {
  const PickLift f;
  sim::DataPtr data(mj_makeData(f.model.get()));
  f.task->Reset(*f.model, *data, 0);
  // Lifted 10 cm but touching nothing (falling): 0.
  data->qpos[f.cube + 0] = 0.1;
  data->qpos[f.cube + 2] = 0.1125;
  mj_forward(f.model.get(), data.get());
  EXPECT_EQ(f.task->Reward(*f.model, *data), 0);

  // The cube between the jaws at home (8.7 cm up; jaw at 0.25 rad, a little wider than the cube),
  // the jaw commanded shut: it is squeezed and held, so a jaw touches it off the table and it is
  // >= 5 cm above its rest: success.
  const int site = mj_name2id(f.model.get(), mjOBJ_SITE, "gripper_site");
  const int jaw = f.actions.dofs()[5].qpos_address;
  data->qpos[jaw] = 0.25;
  mj_forward(f.model.get(), data.get());
  for (int k = 0; k < 3; ++k) data->qpos[f.cube + k] = data->site_xpos[3 * site + k];
  data->ctrl[f.actions.dofs()[5].actuator_id] = -0.17;
  mj_forward(f.model.get(), data.get());
  for (int i = 0; i < 600; ++i) mj_step(f.model.get(), data.get());
  const double reward = f.task->Reward(*f.model, *data);
  EXPECT_EQ(reward, 4);
  EXPECT_TRUE(f.task->IsSuccess(reward));
  EXPECT_GT(data->qpos[f.cube + 2], 0.0125 + 0.05);

  // Back on the table, clear of the jaws: 0.
  data->qpos[f.cube + 0] = 0.1;
  data->qpos[f.cube + 1] = -0.3;
  data->qpos[f.cube + 2] = 0.0125;
  mj_forward(f.model.get(), data.get());
  EXPECT_EQ(f.task->Reward(*f.model, *data), 0);
}

TEST(So100PickLiftTest, ExpertLiftsTheCubeOnFixedSeeds) {
  const PickLift f;
  auto expert = FindPolicy("scripted", f.spec.name).create({*f.model, f.spec, f.actions});
  for (std::uint64_t seed : {1, 2, 3}) {
    const auto [best, success] = Rollout(f, *expert, seed);
    EXPECT_TRUE(success) << "seed " << seed << ": best stage " << best;
  }
}

TEST(So100PickLiftTest, ExpertNeedsThePrivilegedState) {
  const PickLift f;
  auto expert = FindPolicy("scripted_pick_lift", f.spec.name).create({*f.model, f.spec, f.actions});
  expert->Reset(0);
  std::vector<double> state(f.actions.dim());
  ActionChunk chunk;
  EXPECT_THROW(expert->Act(Observation{0, state, {}, nullptr}, chunk), Error);
}

}  // namespace
}  // namespace rsim::policies
