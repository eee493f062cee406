// rsim eval end to end on the scripted ALOHA skill (physics only, so it is fast): results do not
// depend on --jobs, shards merge into the single run, --record edits only the benchmarks block
// and refuses anything but a full-protocol run of the skill's own policy.

#include "eval/eval_command.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "core/error.h"
#include "eval/results.h"
#include "eval/writeback.h"
#include "tests/temp_path.h"

namespace rsim::eval {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

const fs::path kRoot = RSIM_SOURCE_DIR;

// A private workspace: the real scenes, the real suites plus a short one, and a copy of the
// scripted transfer-cube skill whose manifest the test may rewrite.
class EvalTest : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = rsim::testing::MakeTempWorkspace("rsim_eval_test", true);
    std::ofstream(root_ / "eval" / "suites" / "rsim_test_transfer.yaml")
        << "id: rsim_test_transfer\ndescription: Short transfer-cube suite for tests.\n"
           "embodiment: aloha\ntasks: [transfer_cube]\nepisodes: 6\nbase_seed: 2000\nmax_steps: "
           "300\n";
    fs::copy(kRoot / "rskills" / "scripted-aloha-transfer-cube", root_ / "rskills" / "skill",
             fs::copy_options::recursive);
    // Start from a skill with no records: drop the in-tree eval files and scores.
    fs::remove_all(root_ / "rskills" / "skill" / "eval");
    const fs::path manifest = root_ / "rskills" / "skill" / "rskill.yaml";
    std::string text = ReadFile(manifest);
    const std::size_t at = text.find("benchmarks:");
    ASSERT_NE(at, std::string::npos);
    text = text.substr(0, at) + "benchmarks: {}\n";
    std::ofstream(manifest) << text;
    ws_.root = root_;
  }
  void TearDown() override { fs::remove_all(root_); }

  nlohmann::json Eval(EvalOptions o) {
    o.skill = "skill";
    if (o.suite.empty()) o.suite = "rsim_test_transfer";
    o.progress_bar = false;
    std::ostringstream out, err;
    return RunEvaluation(ws_, o, out, err);
  }

  // Budget violations count calls over a time limit: timings too.
  static nlohmann::json WithoutTimings(nlohmann::json j) {
    for (auto& e : j["episodes"]) {
      e.erase("timings_ms");
      e.erase("budget_violations");
    }
    j.erase("provenance");
    j["summary"].erase("step_ms");
    j["summary"].erase("budget_violations");
    for (auto& [task, agg] : j["summary"]["per_task"].items()) {
      agg.erase("step_ms");
      agg.erase("budget_violations");
    }
    j["summary"].erase("wall_s");
    j["summary"].erase("episodes_per_s");
    j["protocol"].erase("jobs");
    j["protocol"].erase("shard");
    j["protocol"].erase("merged_from_shards");
    return j;
  }

  fs::path root_;
  Workspace ws_;
};

TEST_F(EvalTest, SameResultsForOneAndTwoWorkers) {
  const nlohmann::json one = Eval({.jobs = 1, .out = (root_ / "one").string()});
  const nlohmann::json two = Eval({.jobs = 2, .out = (root_ / "two").string()});
  ASSERT_EQ(one["episodes"].size(), 6u);
  EXPECT_EQ(WithoutTimings(one), WithoutTimings(two));
  EXPECT_EQ(one["episodes"][0]["seed"], 2000);
  EXPECT_EQ(one["episodes"][5]["seed"], 2005);
  EXPECT_EQ(one["summary"]["score"], 1.0);
  EXPECT_TRUE(fs::is_regular_file(root_ / "one" / "result.json"));
  EXPECT_EQ(one["provenance"]["scene_sha256"].size(), 4u);  // task.yaml, scene.xml, robot.yaml/xml
  EXPECT_TRUE(one["provenance"].contains("policy_weights_sha256"));
}

TEST_F(EvalTest, AnAverageMaxRewardScoreNeedsRewardsInZeroToOne) {
  std::ofstream(root_ / "eval" / "suites" / "rsim_test_reward.yaml")
      << "id: rsim_test_reward\ndescription: Transfer-cube scored by reward.\n"
         "embodiment: aloha\ntasks: [transfer_cube]\nepisodes: 2\nbase_seed: 2000\n"
         "score: avg_max_reward\n";
  try {
    Eval({.suite = "rsim_test_reward"});
    FAIL() << "a stage reward up to 4 was accepted as a fraction";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("rsim_test_reward.yaml"));
    EXPECT_THAT(e.what(), HasSubstr("task transfer_cube rewards up to 4"));
    EXPECT_THAT(e.what(), HasSubstr("score: success_rate"));
  }
}

TEST_F(EvalTest, ThreeShardsMergeIntoTheSingleRun) {
  const nlohmann::json single = Eval({.jobs = 1, .out = (root_ / "single").string()});
  std::vector<nlohmann::json> shards;
  for (int k = 0; k < 3; ++k) {
    shards.push_back(Eval(
        {.out = (root_ / ("s" + std::to_string(k))).string(), .shard = std::to_string(k) + "/3"}));
    EXPECT_EQ(shards.back()["episodes"].size(), 2u);
  }
  std::swap(shards[0], shards[2]);  // any order
  const nlohmann::json merged = MergeShards(shards);
  EXPECT_EQ(WithoutTimings(merged), WithoutTimings(single));
  EXPECT_THROW(MergeShards({shards[0], shards[1]}), InputError);  // a shard missing
  shards[1]["partial"] = true;
  EXPECT_THROW(MergeShards(shards), InputError);  // an interrupted shard
}

// rsim merge as a Slurm merge job runs it: shard folders in, every unfinished shard named with
// its log, --gate and --record only for the skill the shards evaluated.
TEST_F(EvalTest, MergeOfShardFoldersNamesTheUnfinishedOnesAndRecordsAFullRun) {
  for (int k = 0; k < 2; ++k) {
    Eval({.out = (root_ / ("s" + std::to_string(k))).string(), .shard = std::to_string(k) + "/2"});
  }
  fs::create_directories(root_ / "s2");
  std::ofstream(root_ / "s2" / "slurm.out") << "rsim shard 2/3: attempt 1\n";
  const auto merge = [&](MergeOptions o) {
    o.out = (root_ / "merged.json").string();
    std::ostringstream out, err;
    const int code = MergeCommand(ws_, o, out, err);
    return std::to_string(code) + " " + out.str();
  };
  try {
    merge({.inputs = {(root_ / "s0").string(), (root_ / "s2").string(), (root_ / "s3").string()}});
    FAIL() << "unfinished shards merged";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr((root_ / "s2" / "result.json").string() +
                                    ": error: no shard result: the shard did not finish; expected "
                                    "every shard's result.json; its log: " +
                                    (root_ / "s2" / "slurm.out").string()));
    EXPECT_THAT(e.what(), HasSubstr((root_ / "s3").string() + ": error: no shard result"));
  }
  EXPECT_FALSE(fs::exists(root_ / "merged.json"));
  EXPECT_THROW(merge({.inputs = {(root_ / "s0").string()}, .gate = true}), InputError);

  const std::string recorded = merge({.inputs = {(root_ / "s1").string(), (root_ / "s0").string()},
                                      .skill = "skill",
                                      .record = true});
  EXPECT_THAT(recorded, HasSubstr("0 merged 2 shards (6 episodes, score 1)"));
  EXPECT_THAT(recorded, HasSubstr("recorded rsim_test_transfer = 1"));
  EXPECT_EQ(ReadJsonFile(root_ / "rskills" / "skill" / "eval" / "rsim_test_transfer.json"),
            ReadJsonFile(root_ / "merged.json"));
  // The record just written is the baseline: the same shards pass its gate.
  EXPECT_THAT(merge({.inputs = {(root_ / "s0").string(), (root_ / "s1").string()},
                     .skill = "skill",
                     .gate = true}),
              HasSubstr("gate rsim_test_transfer: no real drop"));
}

TEST_F(EvalTest, RecordEditsOnlyTheBenchmarksBlock) {
  const fs::path manifest = root_ / "rskills" / "skill" / "rskill.yaml";
  const std::string before = ReadFile(manifest);
  Eval({.record = true});
  const std::string after = ReadFile(manifest);
  EXPECT_TRUE(
      fs::is_regular_file(root_ / "rskills" / "skill" / "eval" / "rsim_test_transfer.json"));
  // Every byte outside the benchmarks block is unchanged, comments included.
  const auto strip = [](const std::string& text) {
    const std::size_t begin = text.find("benchmarks:");
    std::size_t end = text.find('\n', begin);
    while (end != std::string::npos && end + 1 < text.size() &&
           (text[end + 1] == ' ' || text[end + 1] == '\t')) {
      end = text.find('\n', end + 1);
    }
    return text.substr(0, begin) + (end == std::string::npos ? "" : text.substr(end + 1));
  };
  EXPECT_EQ(strip(before), strip(after));
  EXPECT_THAT(after, HasSubstr("benchmarks:\n  rsim_test_transfer: 1.0\n"));
  EXPECT_THAT(after, HasSubstr("# rsim's scripted ALOHA transfer-cube expert"));
}

TEST_F(EvalTest, RecordRefusesSmokeRunsAndPolicyOverrides) {
  const fs::path manifest = root_ / "rskills" / "skill" / "rskill.yaml";
  const std::string before = ReadFile(manifest);
  try {
    Eval({.episodes = 2, .record = true});
    ADD_FAILURE() << "a smoke run was recorded";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(),
                HasSubstr("only a full-protocol run of the skill's own policy is recorded"));
    EXPECT_THAT(e.what(), HasSubstr("a smoke run (--episodes 2 of 6)"));
  }
  try {
    Eval({.policy = "hold", .record = true});
    ADD_FAILURE() << "a --policy override was recorded";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("a --policy override (hold)"));
  }
  EXPECT_THROW(Eval({.record = true, .shard = "0/2"}), InputError);
  EXPECT_EQ(ReadFile(manifest), before);
  EXPECT_FALSE(fs::exists(root_ / "rskills" / "skill" / "eval"));
}

TEST_F(EvalTest, ResumeFromATornJournalEqualsTheFullRun) {
  const nlohmann::json full = Eval({.jobs = 2, .out = (root_ / "full").string()});
  EXPECT_FALSE(full.contains("partial"));
  EXPECT_EQ(full["latency"]["per_chunk_ms"], 5.0);  // the skill's latency_budget
  EXPECT_EQ(full["latency"]["hard_limit_ms"], 1000.0);
  // A crash after two episodes, in the middle of appending the third.
  const std::string journal = ReadFile(root_ / "full" / "journal.jsonl");
  std::size_t cut = 0;
  for (int line = 0; line < 3; ++line) cut = journal.find('\n', cut) + 1;
  const std::size_t third_end = journal.find('\n', cut);
  fs::create_directories(root_ / "crashed");
  std::ofstream(root_ / "crashed" / "journal.jsonl", std::ios::binary)
      << journal.substr(0, cut + (third_end - cut) / 2);
  const nlohmann::json resumed =
      Eval({.jobs = 2, .out = (root_ / "crashed").string(), .resume = true});
  EXPECT_EQ(WithoutTimings(resumed), WithoutTimings(full));
  EXPECT_EQ(resumed["provenance"]["resumed_episodes"], 2);
  // The torn line was cut off before appending: the journal reads back whole, 6 episodes.
  const std::string after = ReadFile(root_ / "crashed" / "journal.jsonl");
  EXPECT_EQ(std::count(after.begin(), after.end(), '\n'), 7);
  EXPECT_EQ(after.back(), '\n');
}

TEST_F(EvalTest, ResumeRefusesAnotherRunsJournal) {
  Eval({.episodes = 2, .out = (root_ / "a").string()});
  try {
    Eval({.episodes = 3, .out = (root_ / "a").string(), .resume = true});
    ADD_FAILURE() << "resumed a journal of 2 episodes as a run of 3";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("journal.jsonl:1:1: error: the journal is of another run: "
                                    "'episodes_per_task' differs; got 2; expected 3"));
  }
  try {
    Eval({.out = (root_ / "nothing").string(), .resume = true});
    ADD_FAILURE() << "resumed a folder without a journal";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("no journal to resume"));
  }
  EXPECT_THROW(Eval({.resume = true}), InputError);  // no folder named
}

TEST_F(EvalTest, InterruptedRunIsPartialNeverRecordedAndResumes) {
  const fs::path manifest = root_ / "rskills" / "skill" / "rskill.yaml";
  const std::string before = ReadFile(manifest);
  std::atomic<bool> interrupt{true};  // SIGINT before the first step
  const nlohmann::json partial =
      Eval({.jobs = 2, .out = (root_ / "run").string(), .record = true, .interrupt = &interrupt});
  EXPECT_EQ(partial["partial"], true);
  EXPECT_EQ(partial["episodes"].size(), 0u);
  EXPECT_EQ(ReadJsonFile(root_ / "run" / "result.json")["partial"], true);
  EXPECT_EQ(ReadFile(manifest), before);
  EXPECT_FALSE(fs::exists(root_ / "rskills" / "skill" / "eval"));
  // The interrupted run continues to the full result, and is recorded then.
  const nlohmann::json resumed =
      Eval({.jobs = 2, .out = (root_ / "run").string(), .record = true, .resume = true});
  EXPECT_FALSE(resumed.contains("partial"));
  EXPECT_EQ(resumed["episodes"].size(), 6u);
  EXPECT_THAT(ReadFile(manifest), HasSubstr("rsim_test_transfer: 1.0"));
}

TEST(WritebackTest, BlockFormsAndAbsentBlock) {
  EXPECT_EQ(WithBenchmark("a: 1\nbenchmarks: {}\nb: 2\n", "rsim_x", 0.5),
            "a: 1\nbenchmarks:\n  rsim_x: 0.5\nb: 2\n");
  EXPECT_EQ(
      WithBenchmark("a: 1\nbenchmarks:\n  pusht: 0.6  # theirs\n\n# tail\nb: 2\n", "rsim_x", 1),
      "a: 1\nbenchmarks:\n  pusht: 0.6\n  rsim_x: 1.0\n\n# tail\nb: 2\n");
  EXPECT_EQ(WithBenchmark("a: 1\n# end\n", "rsim_x", 0.25),
            "a: 1\n# end\nbenchmarks:\n  rsim_x: 0.25\n");
  EXPECT_EQ(WithBenchmark("a: 1", "rsim_x", 0.25), "a: 1\nbenchmarks:\n  rsim_x: 0.25\n");
}

}  // namespace
}  // namespace rsim::eval
