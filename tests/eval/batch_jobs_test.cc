// The batch scripts of `rsim submit` (eval/batch_jobs.h) and the command's checks: what each
// script asks the scheduler for, how a shard resumes, what the merge job runs, the paths a
// script cannot carry, and docs/evaluation.md showing exactly what the command writes.

#include "eval/batch_jobs.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "core/error.h"
#include "eval/submit_command.h"

namespace rsim::eval {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;

// The example docs/evaluation.md shows: a checkout at /shared/rsim on the cluster's shared file
// system.
ShardedRun DocsExample() {
  return {.skill = "scripted-aloha-transfer-cube",
          .suite = "rsim_aloha_transfer_cube",
          .shards = 10,
          .jobs = 4,
          .partition = "cpu",
          .time_limit = "30:00",
          .gate = true,
          .record = true,
          .out = "/shared/rsim/results/runs/transfer",
          .rsim = "/shared/rsim/build/eval/rsim",
          .root = "/shared/rsim"};
}

std::string Docs() {
  std::stringstream text;
  text << std::ifstream(std::string(RSIM_SOURCE_DIR) + "/docs/evaluation.md").rdbuf();
  return text.str();
}

TEST(BatchJobsTest, TheArrayAsksForOneRequeueableTaskPerShardLoggingIntoItsFolder) {
  const std::string script = SlurmArrayScript(DocsExample());
  EXPECT_THAT(script, HasSubstr("#SBATCH --array=0-9\n"));
  EXPECT_THAT(script, HasSubstr("#SBATCH --cpus-per-task=4\n"));
  EXPECT_THAT(script, HasSubstr("#SBATCH --requeue\n"));
  EXPECT_THAT(script,
              HasSubstr("#SBATCH --output=/shared/rsim/results/runs/transfer/shard-%a/slurm.out\n"
                        "#SBATCH --open-mode=append\n"));
  EXPECT_THAT(script, HasSubstr("#SBATCH --partition=cpu\n#SBATCH --time=30:00\n"));
  EXPECT_THAT(script, HasSubstr("export RSIM_ROOT=/shared/rsim\n"));
  // A retried task resumes from the journal its earlier attempt left.
  EXPECT_THAT(script, HasSubstr("if [ -f \"$out/journal.jsonl\" ]; then resume=--resume; fi\n"));
  EXPECT_THAT(script,
              HasSubstr("exec /shared/rsim/build/eval/rsim eval --skill "
                        "scripted-aloha-transfer-cube --suite rsim_aloha_transfer_cube --shard "
                        "$shard/10 --jobs 4 --out /shared/rsim/results/runs/transfer/shard-$shard "
                        "$resume\n"));
  // The shards themselves never record or gate: the merge job does.
  EXPECT_THAT(script, Not(HasSubstr("--record")));
}

TEST(BatchJobsTest, TheMergeJobMergesEveryShardFolderThenGatesAndRecords) {
  const std::string script = SlurmMergeScript(DocsExample());
  EXPECT_THAT(script, HasSubstr("for k in $(seq 0 9); do "
                                "shards+=(/shared/rsim/results/runs/transfer/shard-$k); done\n"));
  EXPECT_THAT(script, HasSubstr("merge --out /shared/rsim/results/runs/transfer/merged.json "
                                "--skill scripted-aloha-transfer-cube --gate --record "
                                "\"${shards[@]}\"\n"));
  ShardedRun plain = DocsExample();
  plain.gate = plain.record = false;
  EXPECT_THAT(SlurmMergeScript(plain), Not(HasSubstr("--skill")));
  EXPECT_THAT(SlurmMergeScript(plain), Not(HasSubstr("--time")));
}

TEST(BatchJobsTest, ValuesThatNeedQuotingAreQuotedOnce) {
  ShardedRun run = DocsExample();
  run.skill = "/shared/skills/my skill's";
  run.policy = "ws://gpu-box:8000";
  EXPECT_THAT(ShardCommand(run, "3"),
              HasSubstr("--skill '/shared/skills/my skill'\\''s' --suite rsim_aloha_transfer_cube "
                        "--shard 3/10 --jobs 4 --policy ws://gpu-box:8000 --out "));
}

TEST(BatchJobsTest, APathABatchDirectiveCannotCarryIsRefusedByFlag) {
  try {
    CheckBatchPath("--out", "/shared/my results");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("--out: error: a path a batch script's #SBATCH lines cannot "
                                    "carry; got /shared/my results; expected a path without "
                                    "whitespace"));
  }
  EXPECT_THROW(CheckBatchPath("--out", "results/x"), InputError);
  EXPECT_THROW(CheckBatchPath("--out", "/a/%j"), InputError);
  EXPECT_NO_THROW(CheckBatchPath("--out", "/shared/rsim/results/runs/transfer-2026_12"));
}

TEST(BatchJobsTest, TheIndexedJobRunsTheSameShardBodyUnderItsCompletionIndex) {
  ShardedRun run = DocsExample();
  run.root = "/opt/rsim";
  run.rsim = "/opt/rsim/build/eval/rsim";
  run.out = "/results/transfer";
  const std::string job = KubernetesIndexedJob(run, "your-registry/rsim:latest", "rsim-results");
  EXPECT_THAT(job, HasSubstr("metadata: {name: rsim-aloha-transfer-cube}\n"));
  EXPECT_THAT(job, HasSubstr("  completions: 10\n  parallelism: 10\n  completionMode: Indexed\n"));
  EXPECT_THAT(job, HasSubstr("              shard=$JOB_COMPLETION_INDEX\n"));
  EXPECT_THAT(job, HasSubstr("--shard $shard/10 --jobs 4 --out /results/transfer/shard-$shard "
                             "$resume\n"));
  EXPECT_THAT(job, HasSubstr("claimName: rsim-results"));
}

// docs/evaluation.md shows the scripts as rsim writes them (for a checkout at /shared/rsim), so
// the docs cannot drift from the command: regenerate them with the command the docs give.
TEST(BatchJobsTest, TheDocsShowTheScriptsTheCommandWrites) {
  const std::string docs = Docs();
  EXPECT_THAT(docs, HasSubstr(SlurmArrayScript(DocsExample())));
  EXPECT_THAT(docs, HasSubstr(SlurmMergeScript(DocsExample())));
  ShardedRun k8s = DocsExample();
  k8s.root = "/opt/rsim";
  k8s.rsim = "/opt/rsim/build/eval/rsim";
  k8s.out = "/results/transfer";
  EXPECT_THAT(docs,
              HasSubstr(KubernetesIndexedJob(k8s, "your-registry/rsim:latest", "rsim-results")));
}

}  // namespace
}  // namespace rsim::eval
