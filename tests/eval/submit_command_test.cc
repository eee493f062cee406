// `rsim submit`'s checks before anything is written or submitted, each refusal naming the flag,
// the value and the rule, and --dry-run printing what would be submitted. The submission itself
// runs against a real Slurm in slurm_test.cc.

#include "eval/submit_command.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "core/error.h"
#include "tests/temp_path.h"

namespace rsim::eval {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

class SubmitCommandTest : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = rsim::testing::MakeTempWorkspace("rsim_submit_test", true);
    rsim::testing::CopySkillWithoutRecords("scripted-aloha-transfer-cube", root_);
    ws_.root = root_;
  }
  void TearDown() override { fs::remove_all(root_); }

  SubmitOptions Options(int shards) {
    SubmitOptions o;
    o.scheduler = "slurm";
    o.skill = "skill";
    o.suite = "rsim_aloha_transfer_cube";
    o.shards = shards;
    o.out = (root_ / "runs" / "x").string();
    return o;
  }
  // The refusal's message, or "(no error)".
  std::string Refusal(const SubmitOptions& o) {
    std::ostringstream out, err;
    try {
      SubmitCommand(ws_, o, out, err);
    } catch (const InputError& e) {
      return e.what();
    }
    return "(no error)";
  }

  fs::path root_;
  Workspace ws_;
};

TEST_F(SubmitCommandTest, ADryRunPrintsBothScriptsAndTheSbatchCommandsAndWritesNothing) {
  SubmitOptions o = Options(5);
  o.dry_run = true;
  o.jobs = 2;
  o.partition = "cpu";
  o.time_limit = "10:00";
  std::ostringstream out, err;
  ASSERT_EQ(SubmitCommand(ws_, o, out, err), 0);
  EXPECT_THAT(out.str(), HasSubstr("#SBATCH --array=0-4\n#SBATCH --cpus-per-task=2\n"));
  EXPECT_THAT(out.str(), HasSubstr("#SBATCH --partition=cpu\n#SBATCH --time=10:00\n"));
  EXPECT_THAT(out.str(), HasSubstr("--suite rsim_aloha_transfer_cube --shard $shard/5 --jobs 2"));
  EXPECT_THAT(out.str(), HasSubstr("#   sbatch --parsable --dependency=afterany:<array job id> " +
                                   (root_ / "runs" / "x" / "slurm" / "merge.sbatch").string()));
  EXPECT_FALSE(fs::exists(root_ / "runs" / "x"));
}

TEST_F(SubmitCommandTest, ShardCountsOutsideOneToTheEpisodesAreRefused) {
  EXPECT_THAT(Refusal(Options(0)), HasSubstr("--shards: error: too few shards; got 0"));
  SubmitOptions o = Options(9);
  o.episodes = 8;
  EXPECT_THAT(Refusal(o), HasSubstr("--shards: error: more shards than episodes per task; got 9; "
                                    "expected at most 8"));
}

TEST_F(SubmitCommandTest, RecordAndGateAreRefusedWhereTheMergeCouldNotHonourThem) {
  SubmitOptions o = Options(2);
  o.record = true;
  o.episodes = 4;
  EXPECT_THAT(Refusal(o), HasSubstr("--record: error: only a full-protocol run of the skill's "
                                    "own policy is recorded; got --episodes 4"));
  o = Options(2);
  o.gate = true;  // the copied skill has no records
  EXPECT_THAT(Refusal(o), HasSubstr("--gate: error: no record to gate against"));
  EXPECT_THAT(Refusal(o), HasSubstr("--record, or drop --gate"));
}

TEST_F(SubmitCommandTest, AnOutFolderHoldingAnEarlierRunIsRefused) {
  fs::create_directories(root_ / "runs" / "x" / "shard-0");
  EXPECT_THAT(Refusal(Options(2)), HasSubstr("--out: error: the folder holds an earlier run; got " +
                                             (root_ / "runs" / "x").string()));
}

TEST_F(SubmitCommandTest, KubernetesIsPrintedOnlyAndItsOutputLivesOnTheVolume) {
  SubmitOptions o = Options(3);
  o.scheduler = "k8s";
  EXPECT_THAT(Refusal(o), HasSubstr("--dry-run | kubectl apply -f -"));
  o.dry_run = true;
  EXPECT_THAT(Refusal(o), HasSubstr("--out: error: a folder outside the Job's results volume"));
  o.out = "/results/transfer";
  std::ostringstream out, err;
  ASSERT_EQ(SubmitCommand(ws_, o, out, err), 0);
  EXPECT_THAT(out.str(), HasSubstr("completionMode: Indexed"));
  EXPECT_THAT(out.str(), HasSubstr("/opt/rsim/build/eval/rsim eval --skill skill"));
}

TEST_F(SubmitCommandTest, AnUnknownSuiteIsRefusedAsRsimEvalRefusesIt) {
  SubmitOptions o = Options(2);
  o.suite = "rsim_aloha_transfer_cub";
  EXPECT_THAT(Refusal(o), HasSubstr("did you mean 'rsim_aloha_transfer_cube'"));
}

}  // namespace
}  // namespace rsim::eval
