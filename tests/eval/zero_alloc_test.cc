// After warm-up episodes, a physics-only control step of EpisodeRunner (state, policy, action,
// 10 substeps, reward) makes no heap allocation: this binary counts every global operator new
// (tests/counting_allocator.cc).

#include <gtest/gtest.h>

#include <atomic>
#include <filesystem>
#include <vector>

#include "embodiments/registry.h"
#include "eval/rollout.h"
#include "manifest/robot_description.h"
#include "policies/policy.h"
#include "sim/scene.h"
#include "sim/task.h"
#include "tests/counting_allocator.h"

namespace rsim::eval {
namespace {

const std::filesystem::path kRoot = RSIM_SOURCE_DIR;

// Records the allocation counter at every step; allocates nothing itself once reserved.
class AllocationProbe : public StepObserver {
 public:
  explicit AllocationProbe(int steps) { at_step_.reserve(static_cast<std::size_t>(steps)); }
  void OnReset(const mjData&) override {
    at_step_.clear();
    at_reset_ = rsim::testing::HeapAllocations();
  }
  void OnStep(int, const mjData&, double) override {
    at_step_.push_back(rsim::testing::HeapAllocations());
  }
  // Steps whose whole control step (from the reset, or the end of the step before) allocated,
  // and how much.
  std::vector<std::pair<int, long>> Allocating() const {
    std::vector<std::pair<int, long>> out;
    for (std::size_t k = 0; k < at_step_.size(); ++k) {
      const long before = k == 0 ? at_reset_ : at_step_[k - 1];
      if (at_step_[k] != before) out.emplace_back(static_cast<int>(k), at_step_[k] - before);
    }
    return out;
  }
  std::size_t steps() const { return at_step_.size(); }

 private:
  std::vector<long> at_step_;
  long at_reset_ = 0;
};

// Runs `warmup` episodes, then one probed episode; returns the steps that allocated. `watched`:
// with a latency budget, a CallWatch slot and a stop flag, as `rsim eval` runs it.
std::vector<std::pair<int, long>> AllocatingSteps(const char* policy_name, int steps, int warmup,
                                                  std::size_t* probed_steps, bool watched = false) {
  const sim::TaskSpec spec = sim::LoadTaskSpec(kRoot / "embodiments/aloha/transfer_cube/task.yaml");
  const sim::ModelPtr model = sim::LoadModel(spec.scene_xml);
  const manifest::LoadedRobot robot = manifest::LoadRobot(spec.robot_file);
  const sim::ActionMap actions = sim::ActionMap::BuildAll(*model, robot.robot);
  const auto task = embodiments::Builtin().FindTask("aloha", "transfer_cube").create(spec, *model);
  auto policy = embodiments::Builtin()
                    .FindPolicy(policy_name, "aloha", "transfer_cube")
                    .create({*model, spec, actions});
  RolloutConfig config{.max_steps = steps, .substeps = spec.Substeps(*model), .chunks = {}};
  CallWatch watch;
  const std::atomic<bool> stop{false};
  if (watched) {
    config.latency = {.budget_ms = 5, .warmup_ms = 50};
    config.watch = &watch;
    config.stop = &stop;
  }
  EpisodeRunner runner(*model, *task, actions, *policy, nullptr, config);
  for (int e = 0; e < warmup; ++e) {
    const EpisodeResult r = runner.Run(static_cast<std::uint64_t>(e));
    EXPECT_EQ(r.outcome, Outcome::kCompleted) << r.detail;
  }
  AllocationProbe probe(steps);
  const EpisodeResult r = runner.Run(static_cast<std::uint64_t>(warmup), &probe);
  EXPECT_EQ(r.outcome, Outcome::kCompleted) << r.detail;
  *probed_steps = probe.steps();
  return probe.Allocating();
}

std::string Describe(const std::vector<std::pair<int, long>>& steps) {
  std::string text;
  for (std::size_t i = 0; i < steps.size() && i < 10; ++i) {
    text += " step " + std::to_string(steps[i].first) + ": " + std::to_string(steps[i].second);
  }
  return text;
}

TEST(ZeroAlloc, CountingOperatorNewIsInstalled) {
  const long before = rsim::testing::HeapAllocations();
  // through a volatile pointer: the compiler may not elide an allocation whose address escapes
  std::vector<int>* volatile p = new std::vector<int>(100);
  delete p;
  EXPECT_GE(rsim::testing::HeapAllocations() - before, 2);
}

TEST(ZeroAlloc, HoldPolicyControlStepAllocatesNothing) {
  std::size_t probed = 0;
  const auto allocating = AllocatingSteps("hold", 60, 2, &probed);
  EXPECT_EQ(probed, 60u);
  EXPECT_TRUE(allocating.empty()) << allocating.size()
                                  << " allocating steps:" << Describe(allocating);
}

TEST(ZeroAlloc, WatchedControlStepWithALatencyBudgetAllocatesNothing) {
  std::size_t probed = 0;
  const auto allocating = AllocatingSteps("hold", 60, 2, &probed, /*watched=*/true);
  EXPECT_EQ(probed, 60u);
  EXPECT_TRUE(allocating.empty()) << allocating.size()
                                  << " allocating steps:" << Describe(allocating);
}

TEST(ZeroAlloc, AlohaScriptedExpertControlStepAllocatesNothing) {
  std::size_t probed = 0;
  auto allocating = AllocatingSteps("scripted", 400, 1, &probed);
  EXPECT_EQ(probed, 400u);
  // The expert plans its waypoints on the episode's first control step (Plan() and
  // PlanFirstReach() in policies/scripted/aloha_experts.cc fill vectors: 14 allocations today);
  // every later step must allocate nothing.
  if (!allocating.empty() && allocating.front().first == 0) {
    allocating.erase(allocating.begin());
  }
  EXPECT_TRUE(allocating.empty()) << allocating.size()
                                  << " allocating steps:" << Describe(allocating);
}

}  // namespace
}  // namespace rsim::eval
