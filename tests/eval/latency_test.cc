// Latency budget, policy_timeout, the CallWatch slot, the stop flag and the watchdog, on a
// one-DoF slider (physics only): policies that sleep on chosen calls stand in for slow models.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <chrono>
#include <condition_variable>
#include <cstdlib>
#include <future>
#include <limits>
#include <mutex>
#include <thread>
#include <vector>

#include "eval/rollout.h"
#include "eval/watchdog.h"
#include "manifest/robot_description.h"
#include "policies/policy.h"
#include "sim/scene.h"

namespace rsim::eval {
namespace {

using ::testing::HasSubstr;
using namespace std::chrono_literals;

constexpr char kSlider[] = R"(
<mujoco>
  <option timestep="0.01"/>
  <worldbody>
    <body name="cart">
      <joint name="x" type="slide" axis="1 0 0" damping="5"/>
      <geom type="box" size="0.1 0.1 0.1" mass="1"/>
    </body>
  </worldbody>
  <actuator>
    <position name="drive" joint="x" kp="50" ctrlrange="-1 1" group="1"/>
  </actuator>
</mujoco>)";

class StillTask : public sim::Task {
 public:
  void Reset(const mjModel& m, mjData& d, std::uint64_t) const override {
    mj_resetData(&m, &d);
    mj_forward(&m, &d);
  }
  double Reward(const mjModel&, const mjData&) const override { return 0; }
  double max_reward() const override { return 1; }
};

manifest::RobotDescription SliderRobot() {
  manifest::RobotDescription robot;
  robot.name = "slider";
  robot.joints.push_back({.name = "x", .type = "prismatic"});
  manifest::ActionGroup group;
  group.group = 1;
  group.control_mode = "joint_position";
  group.vla_action_key = "action";
  group.n_dof = 1;
  group.dofs.push_back({.joint = "x", .actuator = {.name = "drive"}});
  robot.action_groups.push_back(group);
  return robot;
}

// Answers 0.25 after sleeping delays[call] (0 past the list's end).
class DelayedPolicy : public policies::Policy {
 public:
  explicit DelayedPolicy(std::vector<std::chrono::milliseconds> delays)
      : delays_(std::move(delays)) {}
  void Reset(std::uint64_t) override { call_ = 0; }
  void Act(const policies::Observation&, policies::ActionChunk& chunk) override {
    if (call_ < delays_.size()) std::this_thread::sleep_for(delays_[call_]);
    ++call_;
    chunk.Resize(1, 1);
    chunk.values[0] = 0.25;
  }

 private:
  std::vector<std::chrono::milliseconds> delays_;
  std::size_t call_ = 0;
};

class LatencyTest : public ::testing::Test {
 protected:
  LatencyTest()
      : model_(sim::LoadModelFromString(kSlider)),
        robot_(SliderRobot()),
        actions_(sim::ActionMap::BuildAll(*model_, robot_)) {}

  EpisodeResult Run(policies::Policy& policy, LatencyLimits latency, int steps,
                    CallWatch* watch = nullptr, const std::atomic<bool>* stop = nullptr) {
    RolloutConfig config{.max_steps = steps, .substeps = 1, .chunks = {}, .latency = latency};
    EpisodeRunner runner(*model_, task_, actions_, policy, nullptr, config);
    runner.set_watch(watch);
    runner.set_stop(stop);
    return runner.Run(7);
  }

  sim::ModelPtr model_;
  manifest::RobotDescription robot_;
  sim::ActionMap actions_;
  StillTask task_;
};

TEST(LatencyLimitsTest, FactorsFloorAndWarmup) {
  LatencyLimits l{.budget_ms = 5};
  EXPECT_DOUBLE_EQ(l.ViolationMs(false), 10);
  EXPECT_DOUBLE_EQ(l.HardLimitMs(false), 1000);  // 10 x 5 ms is under the floor
  l.hard_floor_ms = 0;
  EXPECT_DOUBLE_EQ(l.HardLimitMs(false), 50);
  EXPECT_DOUBLE_EQ(l.HardLimitMs(true), 50);  // no warmup_ms: the first call has the budget
  l.warmup_ms = 100;
  EXPECT_DOUBLE_EQ(l.ViolationMs(true), 200);
  EXPECT_DOUBLE_EQ(l.HardLimitMs(true), 1000);
  EXPECT_DOUBLE_EQ(l.ViolationMs(false), 10);
  const LatencyLimits none;  // no budget: nothing is a violation, only the floor ends a call
  EXPECT_EQ(none.ViolationMs(false), std::numeric_limits<double>::infinity());
  EXPECT_DOUBLE_EQ(none.HardLimitMs(true), 1000);
}

// Budgets of 20 ms and more: an undelayed call stays far below them even on a loaded machine.
TEST_F(LatencyTest, SlowCallsAreCountedAndTheEpisodeGoesOn) {
  DelayedPolicy policy({0ms, 100ms, 0ms, 100ms});
  const EpisodeResult r = Run(policy, {.budget_ms = 20, .hard_floor_ms = 0}, 5);
  EXPECT_EQ(r.outcome, Outcome::kCompleted) << r.detail;
  EXPECT_EQ(r.steps, 5);
  EXPECT_EQ(r.budget_violations, 2);
}

TEST_F(LatencyTest, ACallOverTheHardLimitEndsTheEpisodeUnapplied) {
  DelayedPolicy policy({0ms, 0ms, 300ms});
  const EpisodeResult r =
      Run(policy, {.budget_ms = 20, .hard_factor = 4, .hard_floor_ms = 0}, 5);  // limit 80 ms
  EXPECT_EQ(r.outcome, Outcome::kPolicyTimeout);
  EXPECT_EQ(OutcomeName(r.outcome), "policy_timeout");
  EXPECT_EQ(r.steps, 2);  // the late answer of call 3 was never applied
  EXPECT_EQ(r.policy_calls, 3);
  EXPECT_THAT(r.detail, HasSubstr("policy call 3 at step 2 took"));
  EXPECT_THAT(r.detail, HasSubstr("hard limit 80.0 ms (max(4 x budget 20 ms, floor 0 ms))"));
}

TEST_F(LatencyTest, WarmupBudgetCoversTheFirstCallOnly) {
  DelayedPolicy with_warmup({100ms, 0ms, 100ms});
  const EpisodeResult a =
      Run(with_warmup, {.budget_ms = 20, .warmup_ms = 200, .hard_floor_ms = 0}, 3);
  EXPECT_EQ(a.outcome, Outcome::kCompleted) << a.detail;
  EXPECT_EQ(a.budget_violations, 1);  // the third call; the first had 2 x 200 ms
  DelayedPolicy without({100ms, 0ms, 0ms});
  const EpisodeResult b = Run(without, {.budget_ms = 20, .hard_floor_ms = 0}, 3);
  EXPECT_EQ(b.outcome, Outcome::kCompleted) << b.detail;
  EXPECT_EQ(b.budget_violations, 1);  // 100 ms > 2 x 20 ms, but under 10 x 20 ms
}

TEST_F(LatencyTest, RegisteredSlowPolicyViolatesEveryCall) {
  setenv("RSIM_FAULT_SLOW_MS", "12", 1);
  const sim::TaskSpec spec;
  auto policy = policies::FindBuiltinPolicy("slow")->create({*model_, spec, actions_});
  unsetenv("RSIM_FAULT_SLOW_MS");
  const EpisodeResult r = Run(*policy, {.budget_ms = 5}, 4);
  EXPECT_EQ(r.outcome, Outcome::kCompleted) << r.detail;
  EXPECT_EQ(r.budget_violations, 4);
  EXPECT_GE(r.total.policy_ms, 4 * 12.0);
  setenv("RSIM_FAULT_SLOW_MS", "12ms", 1);
  EXPECT_THROW(policies::FindBuiltinPolicy("slow")->create({*model_, spec, actions_}), Error);
  unsetenv("RSIM_FAULT_SLOW_MS");
}

// Reads the watch from inside the call it announces.
class WatchReader : public policies::Policy {
 public:
  explicit WatchReader(const CallWatch& watch) : watch_(watch) {}
  void Reset(std::uint64_t) override {}
  void Act(const policies::Observation&, policies::ActionChunk& chunk) override {
    seen_.push_back(watch_.deadline_ns.load() - watch_.started_ns.load());
    chunk.Resize(1, 1);
    chunk.values[0] = 0;
  }
  std::vector<std::int64_t> seen_;

 private:
  const CallWatch& watch_;
};

TEST_F(LatencyTest, WatchAnnouncesEachCallWithItsDeadline) {
  CallWatch watch;
  WatchReader policy(watch);
  Run(policy, {.budget_ms = 5, .warmup_ms = 300, .hard_floor_ms = 0}, 3, &watch);
  // First call: 10 x warmup 300 ms; later calls 10 x 5 ms. Cleared after each call.
  EXPECT_THAT(policy.seen_, ::testing::ElementsAre(3'000'000'000, 50'000'000, 50'000'000));
  EXPECT_EQ(watch.deadline_ns.load(), 0);
}

TEST_F(LatencyTest, StopFlagEndsTheEpisodeAsInterrupted) {
  DelayedPolicy policy({});
  const std::atomic<bool> stop{true};
  const EpisodeResult r = Run(policy, {}, 5, nullptr, &stop);
  EXPECT_TRUE(r.interrupted);
  EXPECT_EQ(r.steps, 0);
}

// Blocks in its second call until released.
class BlockingPolicy : public policies::Policy {
 public:
  void Reset(std::uint64_t) override { calls_ = 0; }
  void Act(const policies::Observation&, policies::ActionChunk& chunk) override {
    if (++calls_ == 2) {
      std::unique_lock<std::mutex> lock(mutex_);
      released_cv_.wait(lock, [this] { return released_; });
    }
    chunk.Resize(1, 1);
    chunk.values[0] = 0;
  }
  void Release() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      released_ = true;
    }
    released_cv_.notify_all();
  }

 private:
  int calls_ = 0;
  std::mutex mutex_;
  std::condition_variable released_cv_;
  bool released_ = false;
};

TEST_F(LatencyTest, WatchdogFiresForACallThatDoesNotReturn) {
  BlockingPolicy policy;
  std::promise<std::chrono::milliseconds> fired;
  Watchdog watchdog(2, 100ms, [&](int slot, std::chrono::milliseconds running) {
    EXPECT_EQ(slot, 1);
    fired.set_value(running);
  });
  std::future<EpisodeResult> episode = std::async(std::launch::async, [&] {
    return Run(policy, {.budget_ms = 5, .hard_floor_ms = 0}, 4, watchdog.slot(1));
  });
  auto when = fired.get_future();
  ASSERT_EQ(when.wait_for(10s), std::future_status::ready) << "the watchdog never fired";
  EXPECT_GE(when.get(), 150ms);  // 10 x 5 ms + 100 ms margin
  EXPECT_TRUE(watchdog.fired());
  policy.Release();
  const EpisodeResult r = episode.get();
  EXPECT_EQ(r.outcome, Outcome::kPolicyTimeout);  // the call came back, far too late
}

TEST_F(LatencyTest, WatchdogStaysQuietForCallsWithinTheLimit) {
  DelayedPolicy policy({5ms, 5ms, 5ms, 5ms});
  Watchdog watchdog(
      1, 20ms, [](int, std::chrono::milliseconds) { ADD_FAILURE() << "fired"; }, 2ms);
  const EpisodeResult r = Run(policy, {.budget_ms = 5}, 4, watchdog.slot(0));
  EXPECT_EQ(r.outcome, Outcome::kCompleted);
  EXPECT_FALSE(watchdog.fired());
}

}  // namespace
}  // namespace rsim::eval
