// The baselines every task can run (policies/baselines.h): zero, hold, random; and the table of
// built-in policies. Each is driven step by step here so that its actions can be read.

#include "policies/baselines.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "policies/policy.h"
#include "tests/task_fixture.h"

namespace rsim::policies {
namespace {

struct Rollout {
  bool success = false;
  std::vector<std::vector<double>> states;   // state before each step
  std::vector<std::vector<double>> actions;  // action of each step
};

// Runs `steps` control steps of `policy` from the reset of `seed`, recording what it saw and did.
Rollout RunEpisode(const testing::TaskFixture& f, Policy& policy, std::uint64_t seed, int steps) {
  const sim::DataPtr data = f.Reset(seed);
  policy.Reset(seed);
  std::vector<double> state(f.actions.dim());
  ActionChunk chunk;
  Rollout out;
  for (int step = 0; step < steps; ++step) {
    f.actions.ReadState(*data, state);
    policy.Act(Observation{step, state, {}, data.get()}, chunk);
    EXPECT_EQ(chunk.dim, static_cast<int>(f.actions.dim()));
    out.states.push_back(state);
    out.actions.emplace_back(chunk.Row(0).begin(), chunk.Row(0).end());
    f.actions.Apply(chunk.Row(0), *data);
    for (int s = 0; s < f.substeps; ++s) mj_step(f.model.get(), data.get());
    out.success = out.success || f.task->IsSuccess(f.task->Reward(*f.model, *data));
  }
  return out;
}

std::unique_ptr<Policy> Make(const testing::TaskFixture& f, std::string_view name) {
  return FindBuiltinPolicy(name)->create(f.context());
}

TEST(PolicyRegistryTest, EntriesAreSortedAndUnique) {
  const auto& entries = BuiltinPolicies();
  ASSERT_FALSE(entries.empty());
  for (std::size_t i = 1; i < entries.size(); ++i) {
    EXPECT_LT(entries[i - 1].name, entries[i].name);
  }
  EXPECT_EQ(FindBuiltinPolicy("no_such_policy"), nullptr);
}

TEST(BaselineTest, ZeroIsAllZero) {
  const testing::TaskFixture f("aloha", "transfer_cube");
  auto policy = Make(f, "zero");
  const Rollout r = RunEpisode(f, *policy, 1, 5);
  for (const auto& action : r.actions) {
    for (double v : action) EXPECT_EQ(v, 0.0);
  }
}

TEST(BaselineTest, HoldKeepsTheArmsAtTheStartPose) {
  const testing::TaskFixture f("aloha", "transfer_cube");
  auto policy = Make(f, "hold");
  const Rollout r = RunEpisode(f, *policy, 7, 50);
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
  const testing::TaskFixture f("aloha", "insertion");
  auto a = Make(f, "random");
  auto b = Make(f, "random");
  const Rollout r1 = RunEpisode(f, *a, 11, 20);
  const Rollout r2 = RunEpisode(f, *b, 11, 20);
  const Rollout r3 = RunEpisode(f, *a, 12, 20);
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

}  // namespace
}  // namespace rsim::policies
