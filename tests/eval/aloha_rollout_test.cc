// End-to-end episodes on rsim's ALOHA scene: determinism and the run command's contract.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "embodiments/registry.h"
#include "eval/cli.h"
#include "eval/rollout.h"
#include "manifest/robot_description.h"
#include "policies/policy.h"
#include "sim/scene.h"
#include "sim/task.h"
#include "tests/temp_path.h"

namespace rsim::eval {
namespace {

using ::testing::AllOf;
using ::testing::HasSubstr;

const std::filesystem::path kRoot = RSIM_SOURCE_DIR;

class TrajectoryRecorder : public StepObserver {
 public:
  void OnReset(const mjData& d) override {
    qpos.assign(d.qpos, d.qpos + 7);  // not used for comparison beyond the start
    trajectory.clear();
    rewards.clear();
    start.assign(d.qpos + 16, d.qpos + 23);  // the cube's free joint
  }
  void OnStep(int, const mjData& d, double reward) override {
    trajectory.insert(trajectory.end(), d.qpos, d.qpos + nq);
    rewards.push_back(reward);
  }
  int nq = 0;
  std::vector<double> qpos, trajectory, rewards, start;
};

struct Episode {
  EpisodeResult result;
  TrajectoryRecorder recorder;
};

Episode RunScripted(std::uint64_t seed, int steps) {
  const sim::TaskSpec spec = sim::LoadTaskSpec(kRoot / "embodiments/aloha/transfer_cube/task.yaml");
  const sim::ModelPtr model = sim::LoadModel(spec.scene_xml);
  const manifest::LoadedRobot robot = manifest::LoadRobot(spec.robot_file);
  const sim::ActionMap actions = sim::ActionMap::BuildAll(*model, robot.robot);
  const auto task = embodiments::Builtin().FindTask("aloha", "transfer_cube").create(spec, *model);
  auto policy = embodiments::Builtin()
                    .FindPolicy("scripted", "aloha", "transfer_cube")
                    .create({*model, spec, actions});
  EpisodeRunner runner(*model, *task, actions, *policy, nullptr,
                       {.max_steps = steps, .substeps = spec.Substeps(*model), .chunks = {}});
  Episode episode;
  episode.recorder.nq = model->nq;
  episode.result = runner.Run(seed, &episode.recorder);
  return episode;
}

TEST(AlohaRolloutTest, SameSeedGivesABitwiseIdenticalTrajectory) {
  const Episode a = RunScripted(1000, 150);
  const Episode b = RunScripted(1000, 150);
  ASSERT_EQ(a.recorder.trajectory.size(), 150u * 23u);
  EXPECT_EQ(a.recorder.trajectory, b.recorder.trajectory);  // bitwise, not approximately
  EXPECT_EQ(a.recorder.rewards, b.recorder.rewards);
}

TEST(AlohaRolloutTest, DifferentSeedsPlaceTheCubeDifferently) {
  const Episode a = RunScripted(1000, 1);
  const Episode b = RunScripted(1001, 1);
  EXPECT_NE(a.recorder.start, b.recorder.start);
  // Inside the task's ranges: x in [0, 0.2], y in [0.4, 0.6].
  for (const Episode* e : {&a, &b}) {
    EXPECT_GE(e->recorder.start[0], 0.0);
    EXPECT_LE(e->recorder.start[0], 0.2);
    EXPECT_GE(e->recorder.start[1], 0.4);
    EXPECT_LE(e->recorder.start[1], 0.6);
  }
}

struct CliRun {
  int code;
  std::string out, err;
};
CliRun Rsim(std::vector<std::string> args) {
  args.insert(args.begin(), "rsim");
  std::ostringstream out, err;
  const int code = RunCli(args, out, err);
  return {code, out.str(), err.str()};
}

TEST(RunCommandTest, SkillsOwnPolicyThatCannotRunIsExplained) {
  const CliRun run = Rsim({"run", "--skill", "act-aloha-insertion"});
  EXPECT_EQ(run.code, kExitBadInput);
  EXPECT_THAT(run.err,
              AllOf(HasSubstr("cannot run OpenRAL/rskill-act-aloha-insertion's own policy"),
                    HasSubstr("hf://lerobot/act_aloha_sim_insertion_human"),
                    HasSubstr("--policy scripted")));
}

TEST(RunCommandTest, EmbodimentRunWritesJsonWithEveryEpisode) {
  const std::string json = rsim::testing::UniqueTempPath("rsim_run_hold").string() + ".json";
  const CliRun run = Rsim({"run", "--embodiment", "aloha", "--task", "transfer_cube", "--policy",
                           "hold", "--episodes", "2", "--seed", "7", "--json", json});
  ASSERT_EQ(run.code, kExitOk) << run.err;
  EXPECT_THAT(run.out, AllOf(HasSubstr("episode   1/2  seed 7  failure"), HasSubstr("seed 8"),
                             HasSubstr("success 0/2 = 0.0% (95% Wilson 0.0-65.8%)")));
  std::ifstream in(json);
  const nlohmann::json j = nlohmann::json::parse(in);
  ASSERT_EQ(j["episodes"].size(), 2u);
  EXPECT_EQ(j["episodes"][0]["seed"], 7);
  EXPECT_EQ(j["episodes"][0]["outcome"], "completed");
  EXPECT_EQ(j["episodes"][0]["steps"], 400);
  EXPECT_EQ(j["summary"]["success_rate"], 0.0);
  EXPECT_EQ(j["provenance"]["mujoco_version"], "3.17.0");
  std::filesystem::remove(json);
}

TEST(RunCommandTest, UnknownPolicyAndTaskNameTheChoices) {
  const CliRun policy = Rsim({"run", "--embodiment", "aloha", "--policy", "scriptd"});
  EXPECT_EQ(policy.code, kExitBadInput);
  EXPECT_THAT(policy.err, AllOf(HasSubstr("scriptd"), HasSubstr("hold")));
  const CliRun task =
      Rsim({"run", "--embodiment", "aloha", "--task", "transfercube", "--policy", "hold"});
  EXPECT_EQ(task.code, kExitBadInput);
  EXPECT_THAT(task.err, HasSubstr("did you mean 'transfer_cube'?"));
}

TEST(RunCommandTest, GpuRendererFailsInsteadOfFallingBack) {
  const CliRun run = Rsim({"run", "--skill", "act-aloha", "--policy", "hold", "--renderer", "gpu"});
  if (run.code == kExitOk) GTEST_SKIP() << "a GPU EGL device is present";
  EXPECT_EQ(run.code, kExitRuntime);
  EXPECT_THAT(run.err, HasSubstr("GPU"));
}

TEST(RunCommandTest, MismatchedSkillExitsThreeBeforeAnyControl) {
  const CliRun run =
      Rsim({"run", "--skill", "smolvla-base", "--embodiment", "aloha", "--policy", "hold"});
  EXPECT_EQ(run.code, kExitMismatch);
  EXPECT_THAT(run.err, HasSubstr("does not fit aloha"));
}

}  // namespace
}  // namespace rsim::eval
