// A simulation that really diverges: a stiff spring integrated with a far too long timestep
// grows by ~(omega dt)^2 per step until MuJoCo flags it (mjWARN_BADQACC, BADQPOS or BADQVEL) and
// resets the state by itself. The runner must end that episode as `diverged` from the warning
// counters, never score it (the auto-reset puts the slider right on the target), and the next
// episode must run normally.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <vector>

#include "eval/results.h"
#include "eval/rollout.h"
#include "policies/policy.h"
#include "sim/scene.h"

namespace rsim::eval {
namespace {

using ::testing::HasSubstr;

// omega = sqrt(1e8 / 1) = 1e4 rad/s against dt = 0.01 s: explicit integration explodes.
constexpr char kStiffSpring[] = R"(
<mujoco>
  <option timestep="0.01" integrator="Euler"/>
  <worldbody>
    <body name="slider">
      <joint name="x" type="slide" axis="1 0 0" stiffness="1e8" springref="0"/>
      <geom type="box" size="0.05 0.05 0.05" mass="1"/>
    </body>
  </worldbody>
</mujoco>)";

// Success: the slider at rest on the spring's reference (qpos0). Even seeds start it displaced
// (it diverges), odd seeds on the reference (it stays there: no force at all).
class SpringTask : public sim::Task {
 public:
  void Reset(const mjModel& m, mjData& d, std::uint64_t seed) const override {
    mj_resetData(&m, &d);
    d.qpos[0] = seed % 2 == 0 ? 0.1 : 0.0;
    mj_forward(&m, &d);
  }
  double Reward(const mjModel&, const mjData& d) const override {
    return std::abs(d.qpos[0]) < 1e-3 ? 1 : 0;
  }
  double max_reward() const override { return 1; }
};

// No actuators: the action is empty.
class NoAction : public policies::Policy {
 public:
  void Reset(std::uint64_t) override {}
  void Act(const policies::Observation&, policies::ActionChunk& chunk) override {
    chunk.Resize(1, 0);
  }
};

TEST(DivergenceTest, DivergedFromWarningCountersNotScoredAndTheRunGoesOn) {
  const sim::ModelPtr model = sim::LoadModelFromString(kStiffSpring);
  const SpringTask task;
  const sim::ActionMap actions;  // no bound DoF
  NoAction policy;
  EpisodeRunner runner(*model, task, actions, policy, nullptr,
                       {.max_steps = 50, .substeps = 1, .chunks = {}});

  std::vector<EpisodeRecord> records;
  records.push_back({"spring", 0, runner.Run(0)});
  const EpisodeResult& diverged = records.back().result;
  const mjData& d = runner.data();
  const int warnings = d.warning[mjWARN_BADQACC].number + d.warning[mjWARN_BADQPOS].number +
                       d.warning[mjWARN_BADQVEL].number;
  EXPECT_GT(warnings, 0) << "the model did not diverge: the test proves nothing";
  EXPECT_EQ(diverged.outcome, Outcome::kDiverged) << diverged.detail;
  EXPECT_THAT(diverged.detail, HasSubstr("diverged at step "));
  EXPECT_THAT(diverged.detail, HasSubstr("bad q"));
  EXPECT_LT(diverged.steps, 10);  // stopped at the warning, not run to the horizon
  // MuJoCo's reset left the slider exactly on the target: only the outcome tells the truth.
  EXPECT_DOUBLE_EQ(d.qpos[0], 0.0);
  EXPECT_FALSE(diverged.success);
  EXPECT_FALSE(diverged.success_at_end);

  records.push_back({"spring", 1, runner.Run(1)});
  const EpisodeResult& calm = records.back().result;
  EXPECT_EQ(calm.outcome, Outcome::kCompleted) << calm.detail;
  EXPECT_EQ(calm.steps, 50);
  EXPECT_TRUE(calm.success);

  const nlohmann::json summary = Aggregate(records, 0);
  EXPECT_EQ(summary["successes"], 1);
  EXPECT_EQ(summary["outcomes"]["diverged"], 1);
  EXPECT_EQ(summary["outcomes"]["completed"], 1);
  EXPECT_EQ(EpisodeToJson(records[0])["outcome"], "diverged");
}

}  // namespace
}  // namespace rsim::eval
