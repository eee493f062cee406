#include "eval/rollout.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>

#include "manifest/robot_description.h"
#include "sim/scene.h"

namespace rsim::eval {
namespace {

using ::testing::HasSubstr;

// A slider with a position servo; the "task" rewards being past x = 0.5.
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
    <position name="drive" joint="x" kp="50" ctrlrange="-100 100" group="1"/>
  </actuator>
</mujoco>)";

class SliderTask : public sim::Task {
 public:
  void Reset(const mjModel& m, mjData& d, std::uint64_t seed) const override {
    mj_resetData(&m, &d);
    d.qpos[0] = 0.001 * static_cast<double>(seed % 7);
    mj_forward(&m, &d);
  }
  double Reward(const mjModel&, const mjData& d) const override { return d.qpos[0] > 0.5 ? 1 : 0; }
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

// Returns chunk rows filled with 10 * call + row, or a scripted fault.
class ScriptedChunks : public policies::Policy {
 public:
  enum class Fault { kNone, kNan, kThrow, kWrongDim };
  ScriptedChunks(int rows, Fault fault = Fault::kNone, int fault_at_call = 0)
      : rows_(rows), fault_(fault), fault_at_(fault_at_call) {}
  void Reset(std::uint64_t) override { calls_ = 0; }
  void Act(const policies::Observation&, policies::ActionChunk& chunk) override {
    const int call = calls_++;
    if (fault_ == Fault::kThrow && call == fault_at_) throw std::runtime_error("boom");
    chunk.Resize(rows_, fault_ == Fault::kWrongDim && call == fault_at_ ? 2 : 1);
    for (int r = 0; r < chunk.rows; ++r) {
      for (double& v : chunk.Row(r)) v = 10.0 * call + r;
    }
    if (fault_ == Fault::kNan && call == fault_at_) chunk.values[0] = std::nan("");
  }
  int calls() const { return calls_; }

 private:
  int rows_;
  Fault fault_;
  int fault_at_;
  int calls_ = 0;
};

class CtrlRecorder : public StepObserver {
 public:
  void OnReset(const mjData&) override {
    ctrl.clear();
    qpos.clear();
  }
  void OnStep(int, const mjData& d, double) override {
    ctrl.push_back(d.ctrl[0]);
    qpos.push_back(d.qpos[0]);
  }
  std::vector<double> ctrl, qpos;
};

class RolloutTest : public ::testing::Test {
 protected:
  RolloutTest()
      : model_(sim::LoadModelFromString(kSlider)),
        robot_(SliderRobot()),
        actions_(sim::ActionMap::BuildAll(*model_, robot_)) {}

  EpisodeResult Run(policies::Policy& policy, ChunkExecution chunks, int steps = 6,
                    std::uint64_t seed = 1) {
    RolloutConfig config{.max_steps = steps, .substeps = 2, .chunks = chunks};
    EpisodeRunner runner(*model_, task_, actions_, policy, nullptr, config);
    return runner.Run(seed, &recorder_);
  }

  sim::ModelPtr model_;
  manifest::RobotDescription robot_;
  sim::ActionMap actions_;
  SliderTask task_;
  CtrlRecorder recorder_;
};

TEST_F(RolloutTest, ExecutesNActionStepsPerChunk) {
  ScriptedChunks policy(/*rows=*/4);
  const EpisodeResult r = Run(policy, {.n_action_steps = 2, .chunk_size = 4}, /*steps=*/6);
  EXPECT_EQ(r.outcome, Outcome::kCompleted);
  EXPECT_EQ(r.policy_calls, 3);
  EXPECT_THAT(recorder_.ctrl, ::testing::ElementsAre(0, 1, 10, 11, 20, 21));
}

// A policy with an observation history (Policy::ObservesEveryStep): which steps it acted on and
// which it only observed, and, optionally, an Observe that throws at one step.
class HistoryPolicy : public ScriptedChunks {
 public:
  explicit HistoryPolicy(int rows, int throw_at_step = -1)
      : ScriptedChunks(rows), throw_at_(throw_at_step) {}
  bool ObservesEveryStep() const override { return true; }
  void Observe(const policies::Observation& observation) override {
    if (observation.step == throw_at_) throw std::runtime_error("no encoder");
    observed.push_back(observation.step);
  }
  void Act(const policies::Observation& observation, policies::ActionChunk& chunk) override {
    acted.push_back(observation.step);
    ScriptedChunks::Act(observation, chunk);
  }
  std::vector<int> observed, acted;

 private:
  int throw_at_;
};

TEST_F(RolloutTest, APolicyWithAHistoryObservesEveryStepItDoesNotActOn) {
  HistoryPolicy policy(/*rows=*/3);
  const EpisodeResult r = Run(policy, {.n_action_steps = 3, .chunk_size = 3}, /*steps=*/7);
  EXPECT_EQ(r.outcome, Outcome::kCompleted);
  EXPECT_THAT(policy.acted, ::testing::ElementsAre(0, 3, 6));
  EXPECT_THAT(policy.observed, ::testing::ElementsAre(1, 2, 4, 5));
  EXPECT_THAT(recorder_.ctrl, ::testing::ElementsAre(0, 1, 2, 10, 11, 12, 20));

  ScriptedChunks plain(/*rows=*/3);  // the default: observations of its calls only
  EXPECT_FALSE(plain.ObservesEveryStep());
}

TEST_F(RolloutTest, AnObservationThePolicyCannotTakeIsAPolicyErrorOutcome) {
  HistoryPolicy policy(/*rows=*/3, /*throw_at_step=*/2);
  const EpisodeResult r = Run(policy, {.n_action_steps = 3, .chunk_size = 3}, /*steps=*/7);
  EXPECT_EQ(r.outcome, Outcome::kPolicyError);
  EXPECT_EQ(r.detail, "policy: observing step 2: no encoder");
  EXPECT_EQ(r.steps, 2);
}

TEST_F(RolloutTest, WholeChunkWhenNActionStepsIsZero) {
  ScriptedChunks policy(/*rows=*/3);
  const EpisodeResult r = Run(policy, {.n_action_steps = 0, .chunk_size = 3}, /*steps=*/6);
  EXPECT_EQ(r.policy_calls, 2);
  EXPECT_THAT(recorder_.ctrl, ::testing::ElementsAre(0, 1, 2, 10, 11, 12));
}

TEST_F(RolloutTest, TemporalEnsemblingMatchesAHandComputedCase) {
  // Weights exp(-ln2 * i) = 1, 1/2, 1/4 for the oldest, next, newest prediction of a step.
  ScriptedChunks policy(/*rows=*/3);
  Run(policy, {.temporal_ensemble_coefficient = std::log(2.0), .chunk_size = 3}, /*steps=*/4);
  ASSERT_EQ(recorder_.ctrl.size(), 4u);
  EXPECT_DOUBLE_EQ(recorder_.ctrl[0], 0.0);                     // c0[0]
  EXPECT_DOUBLE_EQ(recorder_.ctrl[1], (1.0 + 0.5 * 10) / 1.5);  // c0[1], c1[0]
  EXPECT_DOUBLE_EQ(recorder_.ctrl[2], (2.0 + 0.5 * 11 + 0.25 * 20) / 1.75);
  EXPECT_DOUBLE_EQ(recorder_.ctrl[3], (12.0 + 0.5 * 21 + 0.25 * 30) / 1.75);  // c0 has run out
  EXPECT_EQ(policy.calls(), 4);
}

TEST_F(RolloutTest, NanActionEndsTheEpisodeAsActionInvalidWithoutApplyingIt) {
  ScriptedChunks policy(/*rows=*/1, ScriptedChunks::Fault::kNan, /*fault_at_call=*/2);
  const EpisodeResult r = Run(policy, {.chunk_size = 1});
  EXPECT_EQ(r.outcome, Outcome::kActionInvalid);
  EXPECT_EQ(r.steps, 2);
  EXPECT_THAT(r.detail, HasSubstr("NaN"));
  EXPECT_EQ(recorder_.ctrl.size(), 2u);  // the NaN step never reached the simulation
}

TEST_F(RolloutTest, WrongShapeAndExceptionsBecomeOutcomes) {
  ScriptedChunks wrong(/*rows=*/1, ScriptedChunks::Fault::kWrongDim, 0);
  const EpisodeResult shape = Run(wrong, {.chunk_size = 1});
  EXPECT_EQ(shape.outcome, Outcome::kActionInvalid);
  EXPECT_THAT(shape.detail, HasSubstr("1 x 2; expected rows >= 1 x 1"));
  ScriptedChunks throwing(/*rows=*/1, ScriptedChunks::Fault::kThrow, 1);
  const EpisodeResult thrown = Run(throwing, {.chunk_size = 1});
  EXPECT_EQ(thrown.outcome, Outcome::kPolicyError);
  EXPECT_THAT(thrown.detail, HasSubstr("boom"));
  EXPECT_EQ(thrown.steps, 1);
}

TEST_F(RolloutTest, SameSeedSameTrajectory) {
  ScriptedChunks a(/*rows=*/2), b(/*rows=*/2);
  Run(a, {.chunk_size = 2}, 20, /*seed=*/3);
  const std::vector<double> first = recorder_.qpos;
  Run(b, {.chunk_size = 2}, 20, /*seed=*/3);
  EXPECT_EQ(first, recorder_.qpos);  // bitwise
  Run(b, {.chunk_size = 2}, 20, /*seed=*/4);
  EXPECT_NE(first, recorder_.qpos);
}

TEST_F(RolloutTest, ClampedActionsAreCounted) {
  ScriptedChunks policy(/*rows=*/1);  // actions 0, 10, 20, ... up to 50
  manifest::RobotDescription robot = SliderRobot();
  const std::string xml =
      std::string(kSlider).replace(std::string(kSlider).find("-100 100"), 8, "-15 15");
  sim::ModelPtr model = sim::LoadModelFromString(xml);
  sim::ActionMap actions = sim::ActionMap::BuildAll(*model, robot);
  EpisodeRunner runner(*model, task_, actions, policy, nullptr,
                       {.max_steps = 6, .substeps = 1, .chunks = {.chunk_size = 1}});
  const EpisodeResult r = runner.Run(1, &recorder_);
  EXPECT_EQ(r.clamped_values, 4);  // 20, 30, 40, 50 exceed 15
  EXPECT_DOUBLE_EQ(recorder_.ctrl.back(), 15.0);
}

// A MuJoCo error (here: the arena is too small for the contacts of a falling pile) becomes the
// episode outcome sim_error; the process and the runner carry on.
TEST(RolloutErrorTest, MujocoErrorBecomesAnOutcome) {
  std::string xml = R"(<mujoco><size memory="40K"/><worldbody><geom type="plane" size="5 5 .1"/>)";
  for (int i = 0; i < 30; ++i) {
    xml += "<body pos='" + std::to_string(0.05 * (i % 5)) + " " + std::to_string(0.05 * (i / 5)) +
           " " + std::to_string(0.1 + 0.1 * i) +
           "'><freejoint/><geom type='box' size='.05 .05 .05'/></body>";
  }
  xml +=
      R"(<body name="cart"><joint name="x" type="slide" axis="1 0 0"/><geom type="box" size=".1 .1 .1" contype="0" conaffinity="0"/></body></worldbody>
  <actuator><position name="drive" joint="x" kp="50" group="1"/></actuator></mujoco>)";
  sim::ModelPtr model = sim::LoadModelFromString(xml);
  const manifest::RobotDescription robot = SliderRobot();
  const sim::ActionMap actions = sim::ActionMap::BuildAll(*model, robot);
  SliderTask task;
  ScriptedChunks policy(1);
  EpisodeRunner runner(*model, task, actions, policy, nullptr,
                       {.max_steps = 300, .substeps = 5, .chunks = {.chunk_size = 1}});
  const EpisodeResult r = runner.Run(1);
  EXPECT_EQ(r.outcome, Outcome::kSimError);
  EXPECT_THAT(r.detail, HasSubstr("MuJoCo"));
  // The same runner goes on to the next episode.
  const EpisodeResult again = runner.Run(2);
  EXPECT_EQ(again.outcome, Outcome::kSimError);
}

TEST(WilsonTest, MatchesTheReferenceTable) {
  const Interval a = WilsonInterval(9, 10);
  EXPECT_NEAR(a.low, 0.596, 5e-4);
  EXPECT_NEAR(a.high, 0.982, 5e-4);
  const Interval b = WilsonInterval(25, 50);
  EXPECT_NEAR(b.low, 0.366, 5e-4);
  EXPECT_NEAR(b.high, 0.634, 5e-4);
  const Interval c = WilsonInterval(20, 20);
  EXPECT_NEAR(c.low, 0.839, 5e-4);
  EXPECT_DOUBLE_EQ(c.high, 1.0);
}

}  // namespace
}  // namespace rsim::eval
