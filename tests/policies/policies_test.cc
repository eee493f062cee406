#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

#include "manifest/error.h"
#include "manifest/robot_description.h"
#include "policies/policy.h"
#include "policies/scripted/ik.h"
#include "sim/action_map.h"
#include "sim/mujoco_ptr.h"
#include "sim/scene.h"
#include "sim/task.h"

namespace rsim::policies {
namespace {

using ::testing::HasSubstr;

// One ALOHA task, loaded the way the runner loads it.
struct TaskFixture {
  explicit TaskFixture(const std::string& task_name)
      : spec(sim::LoadTaskSpec(std::string(RSIM_SOURCE_DIR) + "/scenes/aloha/" + task_name +
                               "/task.yaml")),
        model(sim::LoadModel(spec.scene_xml)),
        robot(manifest::LoadRobot(spec.robot_file)),
        actions(sim::ActionMap::BuildAll(*model, robot.robot)),
        task(sim::FindTask(spec.embodiment, spec.name).create(spec, *model)),
        substeps(spec.Substeps(*model)) {}

  PolicyContext context() const { return {*model, spec, actions}; }

  sim::TaskSpec spec;
  sim::ModelPtr model;
  manifest::LoadedRobot robot;
  sim::ActionMap actions;
  std::unique_ptr<sim::Task> task;
  int substeps;
};

struct Rollout {
  bool success = false;
  int success_step = -1;
  double max_reward = 0;
  double act_ms = 0;                         // mean wall time of one Act
  double act_max_ms = 0;                     // the slowest Act (an expert plans on its first)
  std::vector<std::vector<double>> states;   // state before each step
  std::vector<std::vector<double>> actions;  // action of each step
};

// Runs one episode: observe, Act, apply, physics, reward; success when the reward reaches the
// task's maximum at any step.
Rollout RunEpisode(const TaskFixture& f, Policy& policy, std::uint64_t seed, int steps = -1,
                   bool record = false) {
  if (steps < 0) steps = static_cast<int>(f.spec.episode_steps);
  sim::DataPtr data(mj_makeData(f.model.get()));
  f.task->Reset(*f.model, *data, seed);
  policy.Reset(seed);
  std::vector<double> state(f.actions.dim());
  ActionChunk chunk;
  Rollout out;
  double act_seconds = 0;
  for (int step = 0; step < steps; ++step) {
    f.actions.ReadState(*data, state);
    const Observation observation{step, state, {}, data.get()};
    const auto start = std::chrono::steady_clock::now();
    policy.Act(observation, chunk);
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    act_seconds += seconds;
    out.act_max_ms = std::max(out.act_max_ms, 1000.0 * seconds);
    EXPECT_GE(chunk.rows, 1);
    EXPECT_EQ(chunk.dim, static_cast<int>(f.actions.dim()));
    if (record) {
      out.states.push_back(state);
      out.actions.emplace_back(chunk.Row(0).begin(), chunk.Row(0).end());
    }
    f.actions.Apply(chunk.Row(0), *data);
    for (int s = 0; s < f.substeps; ++s) mj_step(f.model.get(), data.get());
    const double reward = f.task->Reward(*f.model, *data);
    out.max_reward = std::max(out.max_reward, reward);
    if (!out.success && f.task->IsSuccess(reward)) {
      out.success = true;
      out.success_step = step;
    }
  }
  out.act_ms = steps > 0 ? 1000.0 * act_seconds / steps : 0;
  return out;
}

std::unique_ptr<Policy> Make(const TaskFixture& f, std::string_view name) {
  return FindPolicy(name, f.spec.name).create(f.context());
}

// The DoF addresses of one arm's joints, from the action map.
std::vector<int> ArmDofs(const TaskFixture& f, const std::string& side) {
  std::vector<int> dofs;
  for (const sim::DofMap& dof : f.actions.dofs()) {
    if (dof.joint.rfind(side + "/", 0) == 0 && !dof.is_gripper) dofs.push_back(dof.dof_address);
  }
  return dofs;
}

TEST(SiteIkTest, ReachesAPoseOfKnownJointsWithoutWritingTheReference) {
  const TaskFixture f("transfer_cube");
  sim::DataPtr data(mj_makeData(f.model.get()));
  f.task->Reset(*f.model, *data, 0);
  const std::vector<double> before(data->qpos, data->qpos + f.model->nq);
  const int site = mj_name2id(f.model.get(), mjOBJ_SITE, "right/gripper_site");
  scripted::SiteIk ik(*f.model, site, ArmDofs(f, "right"));
  ASSERT_EQ(ik.size(), 6u);
  const std::vector<double> home = {0, -0.96, 1.16, 0, -0.3, 0};
  std::vector<double> goal = {0.2, -0.7, 0.9, 0.1, 0.5, -0.3};
  scripted::IkTarget target;
  ik.Forward(*data, goal, target.pos, target.quat);

  std::vector<double> q = home;
  const scripted::IkResult result = ik.Solve(*data, target, q);
  EXPECT_TRUE(result.converged) << result.iterations << " iterations " << result.position_error
                                << " " << result.rotation_error;
  EXPECT_LT(result.position_error, 1e-4);
  EXPECT_LT(result.rotation_error, 1e-3);
  std::array<double, 3> pos;
  std::array<double, 4> quat;
  ik.Forward(*data, q, pos, quat);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(pos[i], target.pos[i], 1e-4);
  EXPECT_EQ(std::vector<double>(data->qpos, data->qpos + f.model->nq), before);

  // Position only: converges as well, from the same seed.
  target.use_orientation = false;
  q = home;
  EXPECT_TRUE(ik.Solve(*data, target, q).converged);
}

TEST(SiteIkTest, UnreachableTargetEndsUnconvergedWithinTheJointRanges) {
  const TaskFixture f("transfer_cube");
  sim::DataPtr data(mj_makeData(f.model.get()));
  f.task->Reset(*f.model, *data, 0);
  const int site = mj_name2id(f.model.get(), mjOBJ_SITE, "left/gripper_site");
  const std::vector<int> dofs = ArmDofs(f, "left");
  scripted::SiteIk ik(*f.model, site, dofs);
  scripted::IkTarget target;
  target.pos = {3.0, 0.5, 0.2};
  std::vector<double> q(ik.size(), 0.0);
  const scripted::IkResult result = ik.Solve(*data, target, q);
  EXPECT_FALSE(result.converged);
  EXPECT_GT(result.position_error, 1.0);
  for (std::size_t j = 0; j < q.size(); ++j) {
    const int joint = f.model->dof_jntid[dofs[j]];
    EXPECT_GE(q[j], f.model->jnt_range[2 * joint]);
    EXPECT_LE(q[j], f.model->jnt_range[2 * joint + 1]);
  }
}

TEST(SiteIkTest, RejectsABadSiteAndAFreeJoint) {
  const TaskFixture f("transfer_cube");
  EXPECT_THROW(scripted::SiteIk(*f.model, f.model->nsite, ArmDofs(f, "left")), Error);
  const int cube = mj_name2id(f.model.get(), mjOBJ_JOINT, "cube_joint");
  try {
    scripted::SiteIk ik(*f.model, 0, {f.model->jnt_dofadr[cube]});
    FAIL() << "expected Error";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("'cube_joint' is not a hinge or slide joint"));
  }
  EXPECT_THROW(scripted::SiteIk(*f.model, 0, {}), Error);
}

TEST(PolicyRegistryTest, EntriesAreSortedAndUnique) {
  const auto& entries = BuiltinPolicies();
  ASSERT_FALSE(entries.empty());
  for (std::size_t i = 1; i < entries.size(); ++i) {
    EXPECT_LT(entries[i - 1].name, entries[i].name);
  }
}

TEST(PolicyRegistryTest, FindsBaselinesForAnyTaskAndExpertsForTheirs) {
  EXPECT_EQ(FindPolicy("zero", "transfer_cube").name, "zero");
  EXPECT_EQ(FindPolicy("hold", "insertion").name, "hold");
  EXPECT_EQ(FindPolicy("random", "some_other_task").name, "random");
  EXPECT_EQ(FindPolicy("scripted", "transfer_cube").name, "scripted_transfer_cube");
  EXPECT_EQ(FindPolicy("scripted", "insertion").name, "scripted_insertion");
  EXPECT_EQ(FindPolicy("scripted_insertion", "insertion").task, "insertion");
}

TEST(PolicyRegistryTest, UnknownPolicyListsThoseServingTheTask) {
  try {
    FindPolicy("scriptd_transfer_cube", "transfer_cube");
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_THAT(what, HasSubstr("no policy 'scriptd_transfer_cube' for task 'transfer_cube'"));
    for (const char* name : {"hold", "random", "zero", "scripted_transfer_cube", "scripted"}) {
      EXPECT_THAT(what, HasSubstr(name));
    }
    EXPECT_THAT(what, ::testing::Not(HasSubstr("scripted_insertion")));
    EXPECT_THAT(what, HasSubstr("did you mean 'scripted_transfer_cube'?"));
  }
}

TEST(PolicyRegistryTest, ExpertOfAnotherTaskIsRefused) {
  try {
    FindPolicy("scripted_insertion", "transfer_cube");
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("serves task 'insertion', not 'transfer_cube'"));
  }
  try {
    FindPolicy("scripted", "no_such_task");
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("no scripted expert for task 'no_such_task'"));
    EXPECT_THAT(e.what(), HasSubstr("hold"));
  }
}

TEST(BaselineTest, ZeroIsAllZero) {
  const TaskFixture f("transfer_cube");
  auto policy = Make(f, "zero");
  const Rollout r = RunEpisode(f, *policy, 1, 5, /*record=*/true);
  for (const auto& action : r.actions) {
    for (double v : action) EXPECT_EQ(v, 0.0);
  }
}

TEST(BaselineTest, HoldKeepsTheArmsAtTheStartPose) {
  const TaskFixture f("transfer_cube");
  auto policy = Make(f, "hold");
  const Rollout r = RunEpisode(f, *policy, 7, 50, /*record=*/true);
  ASSERT_EQ(r.states.size(), 50u);
  const std::vector<double>& start = r.states.front();
  for (const auto& action : r.actions) EXPECT_EQ(action, start);
  double worst = 0;
  for (const auto& state : r.states) {
    for (std::size_t i = 0; i < state.size(); ++i) {
      if (f.actions.dofs()[i].is_gripper) continue;
      worst = std::max(worst, std::abs(state[i] - start[i]));
    }
  }
  EXPECT_LT(worst, 0.02) << "largest arm joint drift, rad";
  EXPECT_FALSE(r.success);
}

TEST(BaselineTest, RandomIsDeterministicPerSeedAndWithinRange) {
  const TaskFixture f("insertion");
  auto a = Make(f, "random");
  auto b = Make(f, "random");
  const Rollout r1 = RunEpisode(f, *a, 11, 20, true);
  const Rollout r2 = RunEpisode(f, *b, 11, 20, true);
  const Rollout r3 = RunEpisode(f, *a, 12, 20, true);
  EXPECT_EQ(r1.actions, r2.actions);
  EXPECT_NE(r1.actions, r3.actions);
  EXPECT_NE(r1.actions[0], r1.actions[1]) << "a fresh draw every step";
  for (const auto& action : r1.actions) {
    for (std::size_t i = 0; i < action.size(); ++i) {
      const sim::DofMap& dof = f.actions.dofs()[i];
      const double ctrl = dof.scale * action[i] + dof.offset;
      EXPECT_GE(ctrl, dof.ctrl_min - 1e-9);
      EXPECT_LE(ctrl, dof.ctrl_max + 1e-9);
    }
  }
}

TEST(ExpertTest, NeedsThePrivilegedState) {
  const TaskFixture f("transfer_cube");
  auto policy = Make(f, "scripted");
  policy->Reset(0);
  std::vector<double> state(f.actions.dim());
  ActionChunk chunk;
  EXPECT_THROW(policy->Act(Observation{0, state, {}, nullptr}, chunk), Error);
}

TEST(ExpertTest, TransferCubeSucceeds) {
  const TaskFixture f("transfer_cube");
  auto policy = Make(f, "scripted");
  for (std::uint64_t seed : {1, 2, 3}) {
    const Rollout r = RunEpisode(f, *policy, seed);
    EXPECT_TRUE(r.success) << "seed " << seed << ": best reward " << r.max_reward;
  }
}

TEST(ExpertTest, InsertionSucceeds) {
  const TaskFixture f("insertion");
  auto policy = Make(f, "scripted");
  for (std::uint64_t seed : {1, 2, 3}) {
    const Rollout r = RunEpisode(f, *policy, seed);
    EXPECT_TRUE(r.success) << "seed " << seed << ": best reward " << r.max_reward;
  }
}

// The success table over seeds 1000..1019 (slow; run with --gtest_also_run_disabled_tests).
}  // namespace
}  // namespace rsim::policies
