// The plan step of rsim eval: which episodes a shard runs, how a journal is matched onto them,
// where shards come from, and that planning refuses bad runs before writing anything.

#include "eval/plan.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>

#include "core/error.h"
#include "tests/temp_path.h"

namespace rsim::eval {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

std::string ErrorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(PlanTest, ShardsPartitionTheEpisodesInTaskThenIndexOrder) {
  const std::vector<EpisodeItem> all = ShardItems(2, 7, {0, 1});
  ASSERT_EQ(all.size(), 14u);
  EXPECT_EQ(all.front().task, 0u);
  EXPECT_EQ(all[7].task, 1u);
  EXPECT_EQ(all[7].index, 0);
  std::vector<int> seen(14, 0);
  for (int k = 0; k < 3; ++k) {
    int previous = -1;
    for (const EpisodeItem& item : ShardItems(2, 7, {k, 3})) {
      EXPECT_EQ(item.index % 3, k);
      const int flat = static_cast<int>(item.task) * 7 + item.index;
      EXPECT_GT(flat, previous);  // the single run's order within each shard
      previous = flat;
      ++seen[static_cast<std::size_t>(flat)];
    }
  }
  for (int count : seen) EXPECT_EQ(count, 1);
}

EpisodeRecord Record(const std::string& task, int index) {
  EpisodeRecord r;
  r.task = task;
  r.index = index;
  r.result.seed = 1000 + static_cast<std::uint64_t>(index);
  return r;
}

TEST(PlanTest, AJournalFillsItsEpisodesAndLeavesTheRestPending) {
  const std::vector<std::string> tasks = {"a", "b"};
  const std::vector<EpisodeItem> items = ShardItems(2, 3, {0, 1});
  const JournalMatch m = MatchJournal(tasks, items, {Record("b", 1), Record("a", 0)}, "j.jsonl");
  ASSERT_EQ(m.records.size(), 6u);
  EXPECT_TRUE(m.records[0].has_value());
  EXPECT_TRUE(m.records[4].has_value());
  EXPECT_EQ(m.records[4]->task, "b");
  EXPECT_EQ(m.pending, (std::vector<std::size_t>{1, 2, 3, 5}));
}

TEST(PlanTest, AForeignOrRepeatedJournalEpisodeIsRefusedByName) {
  const std::vector<std::string> tasks = {"a"};
  const std::vector<EpisodeItem> items = ShardItems(1, 4, {1, 2});  // episodes 1 and 3
  const std::string foreign =
      ErrorOf([&] { MatchJournal(tasks, items, {Record("a", 2)}, "out/journal.jsonl"); });
  EXPECT_THAT(foreign, HasSubstr("out/journal.jsonl"));
  EXPECT_THAT(foreign, HasSubstr("a #2"));
  EXPECT_THAT(foreign, HasSubstr("not one of this run's"));
  const std::string repeated = ErrorOf([&] {
    MatchJournal(tasks, items, {Record("a", 3), Record("a", 3)}, "out/journal.jsonl");
  });
  EXPECT_THAT(repeated, HasSubstr("a #3"));
}

TEST(PlanTest, ShardFromFlagSlurmAndKubernetes) {
  setenv("SLURM_ARRAY_TASK_ID", "7", 1);
  setenv("SLURM_ARRAY_TASK_MIN", "5", 1);
  setenv("SLURM_ARRAY_TASK_COUNT", "4", 1);
  Shard s = ResolveShard("");
  EXPECT_EQ(s.index, 2);
  EXPECT_EQ(s.count, 4);
  unsetenv("SLURM_ARRAY_TASK_ID");
  setenv("JOB_COMPLETION_INDEX", "1", 1);
  setenv("RSIM_SHARD_COUNT", "3", 1);
  s = ResolveShard("");
  EXPECT_EQ(s.index, 1);
  EXPECT_EQ(s.count, 3);
  unsetenv("JOB_COMPLETION_INDEX");
  EXPECT_EQ(ResolveShard("2/5").index, 2);
  EXPECT_THAT(ErrorOf([] { ResolveShard("5/5"); }), HasSubstr("0 <= K < N"));
  EXPECT_THAT(ErrorOf([] { ResolveShard("a/b"); }), HasSubstr("K/N"));
}

class PlanEvaluationTest : public ::testing::Test {
 protected:
  void SetUp() override { ws_.root = RSIM_SOURCE_DIR; }
  EvalOptions Options() const {
    EvalOptions o;
    o.skill = "scripted-aloha-transfer-cube";
    o.suite = "rsim_aloha_transfer_cube";
    o.out = out_.string();
    return o;
  }
  Workspace ws_;
  const fs::path out_ = rsim::testing::UniqueTempPath("rsim_plan_test");
};

TEST_F(PlanEvaluationTest, APlanDecidesEverythingAndWritesNothing) {
  EvalOptions o = Options();
  o.episodes = 3;
  o.shard = "1/2";
  const EvalPlan plan = PlanEvaluation(ws_, o);
  ASSERT_EQ(plan.items.size(), 1u);
  EXPECT_EQ(plan.items[0].index, 1);
  EXPECT_FALSE(plan.full_protocol);
  EXPECT_EQ(plan.out_dir, out_);
  EXPECT_EQ(plan.identity["shard"]["count"], 2);
  EXPECT_EQ(plan.identity["suite_sha256"].get<std::string>().size(), 64u);
  EXPECT_FALSE(plan.scene_sha256.empty());
  EXPECT_EQ(plan.skill_name(), "rsim/scripted-aloha-transfer-cube");
  EXPECT_FALSE(fs::exists(out_));  // the journal is the execute step's
}

TEST_F(PlanEvaluationTest, BadRunsAreRefusedWithTheRule) {
  EvalOptions o = Options();
  o.suite = "rsim_aloha_transfer_cub";
  const std::string unknown = ErrorOf([&] { PlanEvaluation(ws_, o); });
  EXPECT_THAT(unknown, HasSubstr("rsim_aloha_transfer_cub"));
  EXPECT_THAT(unknown, HasSubstr("rsim_aloha_transfer_cube"));  // the closest valid id
  o = Options();
  o.episodes = 2;
  o.record = true;
  const std::string smoke = ErrorOf([&] { PlanEvaluation(ws_, o); });
  EXPECT_THAT(smoke, HasSubstr("--record"));
  EXPECT_THAT(smoke, HasSubstr("a smoke run (--episodes 2 of 50)"));
  o = Options();
  o.jobs = 0;
  EXPECT_THAT(ErrorOf([&] { PlanEvaluation(ws_, o); }), HasSubstr("--jobs"));
  o = Options();
  o.out.clear();
  o.resume = true;
  EXPECT_THAT(ErrorOf([&] { PlanEvaluation(ws_, o); }), HasSubstr("--resume OUT_DIR"));
  EXPECT_FALSE(fs::exists(out_));
}

TEST_F(PlanEvaluationTest, ARunWithoutASkillNeedsAPolicyAndIsNeverRecorded) {
  EvalOptions o = Options();
  o.skill.clear();
  const std::string neither = ErrorOf([&] { PlanEvaluation(ws_, o); });
  EXPECT_THAT(neither, HasSubstr("--skill"));
  EXPECT_THAT(neither, HasSubstr("neither --skill nor --policy"));
  EXPECT_THAT(neither, HasSubstr("--policy scripted"));
  o.policy = "scripted";
  o.record = true;
  EXPECT_THAT(ErrorOf([&] { PlanEvaluation(ws_, o); }),
              HasSubstr("a record belongs to a skill; got no --skill"));
  o.record = false;
  o.episodes = 1;
  const EvalPlan plan = PlanEvaluation(ws_, o);
  EXPECT_TRUE(plan.skill_name().is_null());
  EXPECT_EQ(plan.policy_name(), "scripted_transfer_cube");
  EXPECT_FALSE(fs::exists(out_));
}

// Each task of a multi-task suite runs its own expert under --policy scripted: the run names the
// policy "scripted", not the first task's expert.
TEST(MultiTaskPlanTest, EachTaskRunsItsOwnExpertAndTheRunSaysScripted) {
  if (!fs::exists(fs::path(RSIM_SOURCE_DIR) / ".deps/metaworld-3.1.1/.complete")) {
    GTEST_SKIP() << "no Meta-World assets: run bash scripts/fetch_metaworld.sh";
  }
  EvalOptions o;
  o.suite = "metaworld_mt10";
  o.policy = "scripted";
  o.episodes = 1;
  o.out = rsim::testing::UniqueTempPath("rsim_mt10_plan").string();
  const EvalPlan plan = PlanEvaluation(Workspace{RSIM_SOURCE_DIR}, o);
  ASSERT_EQ(plan.sessions.size(), 10u);
  EXPECT_EQ(plan.sessions[3]->policy().name, std::string("scripted_door_open_metaworld"));
  EXPECT_EQ(plan.policy_name(), "scripted");
  EXPECT_EQ(plan.identity["policy"], "scripted");
  for (const char* task :
       {"reach", "push", "pick_place", "door_open", "drawer_open", "drawer_close",
        "button_press_topdown", "peg_insert_side", "window_open", "window_close"}) {
    EXPECT_TRUE(
        plan.scene_sha256.contains(std::string("sawyer/metaworld_ledger/") + task + ".json"))
        << "every task's ledger is in the run's provenance: " << task;
  }
}

// A reference suite runs on the scene files its reference block pins, or is refused before
// anything is written, naming the suite's key, both hashes and the package.
TEST(ReferencePlanTest, ARunOnOtherSceneFilesThanTheReferencesIsRefused) {
  const fs::path package = fs::path(RSIM_SOURCE_DIR) / ".deps/gym_aloha-0.1.5";
  if (!fs::exists(package / ".complete")) {
    GTEST_SKIP() << "no " << package << ": run bash scripts/fetch_gym_aloha.sh";
  }
  const fs::path root = rsim::testing::MakeTempWorkspace("rsim_reference_plan", true);
  fs::create_directory_symlink(fs::path(RSIM_SOURCE_DIR) / ".deps", root / ".deps");
  rsim::testing::CopySkillWithoutRecords("scripted-aloha-transfer-cube", root);
  const Workspace ws{root};
  EvalOptions o;
  o.skill = "skill";
  o.suite = "aloha_transfer_cube";
  o.policy = "scripted";
  o.out = (root / "out").string();
  const EvalPlan plan = PlanEvaluation(ws, o);
  ASSERT_TRUE(plan.suite.reference.has_value());
  EXPECT_EQ(plan.first().policy().name, "scripted_transfer_cube_gym_aloha");

  const fs::path suite = root / "eval/suites/aloha_transfer_cube.yaml";
  std::stringstream text;
  text << std::ifstream(suite).rdbuf();
  std::string yaml = text.str();
  const std::string key = "bimanual_viperx_transfer_cube.xml: ";
  const std::size_t at = yaml.find(key) + key.size();
  const std::string pinned = yaml.substr(at, 64);
  yaml.replace(at, 64, std::string(64, 'a'));
  std::ofstream(suite) << yaml;
  const std::string error = ErrorOf([&] { PlanEvaluation(ws, o); });
  EXPECT_THAT(error, HasSubstr(suite.string() + ": reference.scene_sha256.../.deps/gym_aloha-0.1.5/"
                                                "assets/bimanual_viperx_transfer_cube.xml"));
  EXPECT_THAT(error,
              HasSubstr("the tasks load another version of gym-aloha's file; got sha256 " + pinned +
                        "; expected sha256 " + std::string(64, 'a') + " (gym-aloha 0.1.5)"));
  EXPECT_FALSE(fs::exists(root / "out"));
  fs::remove_all(root);
}

}  // namespace
}  // namespace rsim::eval
