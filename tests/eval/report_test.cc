// The report step of rsim eval: the console summary of a results file, and the refusals of
// rsim merge, each naming the shard and what is wrong. Results here are written inline.

#include "eval/report.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <sstream>

#include "core/error.h"

namespace rsim::eval {
namespace {

using ::testing::HasSubstr;

nlohmann::json Result(int shard, int shards, bool partial = false) {
  nlohmann::json j = nlohmann::json::parse(R"({
    "kind": "suite", "suite": "rsim_x", "skill": "s", "policy": "p", "embodiment": "aloha",
    "tasks": ["a", "b"],
    "protocol": {"episodes_per_task": 7, "suite_episodes_per_task": 7, "jobs": 2,
                 "shard": {"index": 0, "count": 1}},
    "provenance": {"scene_sha256": {"aloha/a/scene.xml": "00"}, "suite_sha256": "11"},
    "episodes": [],
    "summary": {"wall_s": 1.5, "score": 0.5, "score_metric": "success_rate",
                "per_task": {"a": {"successes": 3, "episodes": 4, "success_rate": 0.75,
                                   "success_rate_wilson95": [0.3, 0.95]}}}})");
  j["protocol"]["shard"] = {{"index", shard}, {"count", shards}};
  if (partial) j["partial"] = true;
  return j;
}

std::string MergeError(const std::vector<nlohmann::json>& shards) {
  try {
    MergeShards(shards);
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(ReportTest, TheSummaryNamesTheRunEachTaskAndTheFile) {
  std::ostringstream out;
  PrintSuiteSummary(out, Result(0, 1), "runs/x/result.json");
  EXPECT_THAT(out.str(), HasSubstr("suite rsim_x: s with p, 0 episodes on 2 worker(s) in 1.5 s"));
  EXPECT_THAT(out.str(), HasSubstr("  a: 3/4 = 75.0% (95% Wilson 30.0-95.0%)"));
  EXPECT_THAT(out.str(), HasSubstr("score 0.5000 (success_rate)  ->  runs/x/result.json"));
  EXPECT_THAT(out.str(), ::testing::Not(HasSubstr("interrupted")));
}

TEST(ReportTest, APartialShardSaysHowManyOfItsEpisodesFinishedAndHowToContinue) {
  std::ostringstream out;
  PrintSuiteSummary(out, Result(1, 3, true), "runs/x/result.json");
  // Shard 1/3 of 7 episodes per task runs episodes 1 and 4 of each of the two tasks.
  EXPECT_THAT(out.str(), HasSubstr("interrupted: 0 of 4 episodes finished"));
  EXPECT_THAT(out.str(), HasSubstr("continue with --resume runs/x"));
}

TEST(ReportTest, MergeRefusesIncompleteOrForeignShardSetsByName) {
  EXPECT_THAT(MergeError({Result(0, 3), Result(2, 3)}), HasSubstr("missing shard; got 1/3"));
  EXPECT_THAT(MergeError({Result(0, 2), Result(0, 2)}), HasSubstr("0/2"));
  EXPECT_THAT(MergeError({Result(0, 2), Result(1, 2, true)}), HasSubstr("interrupted"));
  nlohmann::json other = Result(1, 2);
  other["suite"] = "rsim_y";
  EXPECT_THAT(MergeError({Result(0, 2), other}), HasSubstr("shards disagree on suite"));
  other = Result(1, 2);
  other["provenance"]["suite_sha256"] = "22";
  EXPECT_THAT(MergeError({Result(0, 2), other}), HasSubstr("different scene or suite files"));
  EXPECT_THAT(MergeError({}), HasSubstr("no shard files"));
}

TEST(ReportTest, MergeRefusesShardsOfOtherModelFilesOrAnotherBuild) {
  for (const char* key : {"policy_weights_sha256", "manifest_sha256", "git_revision", "kernel_path",
                          "mujoco_version"}) {
    nlohmann::json a = Result(0, 2), b = Result(1, 2);
    a["provenance"][key] = "aaa";
    b["provenance"][key] = "bbb";
    EXPECT_THAT(MergeError({a, b}), HasSubstr(std::string("shards disagree on provenance.") + key +
                                              "; got \"bbb\" in shard 1/2 (shard input 2); "
                                              "expected \"aaa\", as in shard input 1"));
  }
  nlohmann::json a = Result(0, 2), b = Result(1, 2);
  a["provenance"]["fingerprint"] = {{"executor", "1"}, {"physics", "2"}};
  b["provenance"]["fingerprint"] = {{"executor", "1"}, {"physics", "3"}};
  EXPECT_THAT(MergeError({a, b}), HasSubstr("shards disagree on provenance.fingerprint"));
}

TEST(ReportTest, ADuplicatedShardNamesBothFiles) {
  try {
    MergeShards({Result(0, 2), Result(1, 2), Result(1, 2)},
                {"runs/s0/result.json", "runs/s1/result.json", "runs/s1-again/result.json"});
    FAIL() << "a duplicated shard merged";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("duplicated shard; got shard 1/2 (runs/s1-again/result.json); "
                                    "expected each shard once; runs/s1/result.json holds it too"));
  }
}

}  // namespace
}  // namespace rsim::eval
