// WidowX put_on_towel: the task's layout, reset and reward stages on hand-made states, and the
// scripted expert on fixed seeds.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdint>
#include <string>
#include <vector>

#include "manifest/compatibility.h"
#include "manifest/error.h"
#include "manifest/robot_description.h"
#include "policies/policy.h"
#include "sim/action_map.h"
#include "sim/mujoco_ptr.h"
#include "sim/scene.h"
#include "sim/task.h"

namespace rsim::policies {
namespace {

struct PutOnTowel {
  PutOnTowel()
      : spec(sim::LoadTaskSpec(std::string(RSIM_SOURCE_DIR) +
                               "/scenes/widowx/put_on_towel/task.yaml")),
        model(sim::LoadModel(spec.scene_xml)),
        robot(manifest::LoadRobot(spec.robot_file)),
        actions(sim::ActionMap::BuildAll(*model, robot.robot)),
        task(sim::FindTask(spec.embodiment, spec.name).create(spec, *model)),
        substeps(spec.Substeps(*model)),
        spoon(Adr("spoon_joint")),
        towel(Adr("towel_joint")) {}

  int Adr(const char* joint) const {
    return model->jnt_qposadr[mj_name2id(model.get(), mjOBJ_JOINT, joint)];
  }
  std::vector<double> Qpos(const mjData& d) const { return {d.qpos, d.qpos + model->nq}; }

  sim::TaskSpec spec;
  sim::ModelPtr model;
  manifest::LoadedRobot robot;
  sim::ActionMap actions;
  std::unique_ptr<sim::Task> task;
  int substeps;
  int spoon, towel;  // qpos addresses of the free joints
};

// Runs `policy` for the task's horizon; returns the best reward, whether a step succeeded and
// whether the last one did.
struct Outcome {
  double best = 0;
  bool success = false;
  bool success_at_end = false;
};
Outcome Rollout(const PutOnTowel& f, Policy& policy, std::uint64_t seed) {
  sim::DataPtr data(mj_makeData(f.model.get()));
  f.task->Reset(*f.model, *data, seed);
  policy.Reset(seed);
  std::vector<double> state(f.actions.dim());
  ActionChunk chunk;
  Outcome out;
  for (int step = 0; step < f.spec.episode_steps; ++step) {
    f.actions.ReadState(*data, state);
    policy.Act(Observation{step, state, {}, data.get()}, chunk);
    EXPECT_EQ(f.actions.Apply(chunk.Row(0), *data), 0) << "step " << step;
    for (int s = 0; s < f.substeps; ++s) mj_step(f.model.get(), data.get());
    const double reward = f.task->Reward(*f.model, *data);
    out.best = std::max(out.best, reward);
    out.success_at_end = f.task->IsSuccess(reward);
    out.success = out.success || out.success_at_end;
  }
  for (int w = 0; w < mjNWARNING; ++w) EXPECT_EQ(data->warning[w].number, 0) << "warning " << w;
  return out;
}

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

TEST(WidowxPutOnTowelTest, ResetDependsOnlyOnTheSeedAndNeverStartsOnTheTowel) {
  const PutOnTowel f;
  sim::DataPtr a(mj_makeData(f.model.get())), b(mj_makeData(f.model.get()));
  f.task->Reset(*f.model, *a, 7);
  for (int i = 0; i < 50; ++i) mj_step(f.model.get(), a.get());
  f.task->Reset(*f.model, *a, 7);
  f.task->Reset(*f.model, *b, 7);
  EXPECT_EQ(f.Qpos(*a), f.Qpos(*b));
  f.task->Reset(*f.model, *b, 8);
  EXPECT_NE(f.Qpos(*a), f.Qpos(*b));
  for (std::uint64_t seed = 0; seed < 20; ++seed) {
    f.task->Reset(*f.model, *a, seed);
    EXPECT_GE(a->qpos[f.spoon + 1], 0.06);
    EXPECT_LE(a->qpos[f.towel + 1], -0.08);
    EXPECT_EQ(f.task->Reward(*f.model, *a), 0) << "seed " << seed;
  }
}

TEST(WidowxPutOnTowelTest, RewardStagesOnHandMadeStates) {
  const PutOnTowel f;
  sim::DataPtr data(mj_makeData(f.model.get()));
  f.task->Reset(*f.model, *data, 3);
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

TEST(WidowxPutOnTowelTest, ExpertPutsTheSpoonOnTheTowelOnFixedSeeds) {
  const PutOnTowel f;
  auto expert = FindPolicy("scripted", f.spec.name).create({*f.model, f.spec, f.actions});
  for (std::uint64_t seed : {1, 2, 3}) {
    const Outcome out = Rollout(f, *expert, seed);
    EXPECT_TRUE(out.success) << "seed " << seed << ": best stage " << out.best;
    EXPECT_TRUE(out.success_at_end) << "seed " << seed;  // SimplerEnv's convention
  }
}

TEST(WidowxPutOnTowelTest, ExpertNeedsTheGripperAndThePrivilegedState) {
  const PutOnTowel f;
  auto expert =
      FindPolicy("scripted_put_on_towel", f.spec.name).create({*f.model, f.spec, f.actions});
  expert->Reset(0);
  std::vector<double> state(f.actions.dim());
  ActionChunk chunk;
  EXPECT_THROW(expert->Act(Observation{0, state, {}, nullptr}, chunk), Error);
  // Bound to the arm group alone (a joint_position-only skill): refused.
  const manifest::ActuatorBinding arm{0, 1, 6, "action", 0};
  const sim::ActionMap arm_only = sim::ActionMap::Build(*f.model, f.robot.robot, {arm});
  EXPECT_THROW(FindPolicy("scripted", f.spec.name).create({*f.model, f.spec, arm_only}), Error);
}

}  // namespace
}  // namespace rsim::policies
