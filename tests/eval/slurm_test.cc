// `rsim submit slurm` against a real Slurm: a one-node cluster (munged, slurmctld, slurmd from
// Debian's packages) started for each case on this machine's loopback by
// scripts/slurm/local_cluster.sh, and stopped by its daemons' process ids when the case ends,
// pass or fail. The cases: a 4-shard array merges into exactly the single local run's result
// (timings aside) and records it; an array task requeued mid-run (`scontrol requeue`) continues
// from its journal and the merge is unchanged; a shard that fails for good fails the merge job,
// named, and nothing is recorded; a Slurm nightly pages the merged results after every merge.

#include <unistd.h>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <thread>

#include "eval/results.h"
#include "eval/subprocess.h"
#include "tests/temp_path.h"

namespace rsim::eval {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using Clock = std::chrono::steady_clock;

const fs::path kRoot = RSIM_SOURCE_DIR;
constexpr const char* kSuite = "rsim_test_slurm";
constexpr int kEpisodes = 32;

std::string ReadText(const fs::path& file) {
  std::stringstream text;
  text << std::ifstream(file).rdbuf();
  return text.str();
}

double Seconds(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

// What two runs of one suite share: everything but timings, the provenance (the command, the
// clock) and how the run was split.
nlohmann::json WithoutTimings(nlohmann::json j) {
  for (auto& e : j["episodes"]) {
    e.erase("timings_ms");
    e.erase("budget_violations");
  }
  j.erase("provenance");
  j.erase("latency");
  nlohmann::json& summary = j["summary"];
  for (const char* key : {"step_ms", "budget_violations", "wall_s", "episodes_per_s"})
    summary.erase(key);
  for (auto& [task, t] : summary["per_task"].items()) {
    t.erase("step_ms");
    t.erase("budget_violations");
  }
  j["protocol"].erase("jobs");
  j["protocol"].erase("merged_from_shards");
  return j;
}

// The cluster of one test case, in its own folder; every Slurm client the test and rsim start
// finds it through SLURM_CONF.
class LocalSlurm : public ::testing::Environment {
 public:
  void SetUp() override {
    dir_ = rsim::testing::UniqueTempPath("rsim_slurm_cluster");
    const ProcessOutput started = RunProcess(
        {"bash", (kRoot / "scripts/slurm/local_cluster.sh").string(), "start", dir_.string()});
    ASSERT_EQ(started.exit_code, 0)
        << "the one-node Slurm did not start (scripts/setup.sh installs Debian's slurmctld, "
           "slurmd, slurm-client and munge):\n"
        << started.out << started.err << ReadText(dir_ / "log" / "slurmctld.log")
        << ReadText(dir_ / "log" / "slurmd.log");
    setenv("SLURM_CONF", (dir_ / "slurm.conf").c_str(), 1);
  }
  void TearDown() override {
    RunProcess(
        {"bash", (kRoot / "scripts/slurm/local_cluster.sh").string(), "stop", dir_.string()});
    fs::remove_all(dir_);
  }

 private:
  fs::path dir_;
};

const auto* const kCluster = ::testing::AddGlobalTestEnvironment(new LocalSlurm);

// A job's state and exit code as slurmctld reports them ("COMPLETED", "0:0"), or empty once it
// has forgotten the job.
struct JobState {
  std::string state;
  std::string exit_code;
};

JobState StateOf(const std::string& job) {
  const ProcessOutput p = RunProcess({"scontrol", "show", "job", "-o", job});
  static const std::regex kState(R"(JobState=(\S+))"), kExit(R"( ExitCode=(\S+))");
  std::smatch state, exit_code;
  if (!std::regex_search(p.out, state, kState)) return {};
  std::regex_search(p.out, exit_code, kExit);
  return {state[1], exit_code.size() > 1 ? exit_code[1].str() : ""};
}

bool Finished(const JobState& s) {
  return !s.state.empty() && s.state != "PENDING" && s.state != "RUNNING" &&
         s.state != "CONFIGURING" && s.state != "COMPLETING" && s.state != "REQUEUED";
}

class SlurmTest : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = rsim::testing::MakeTempWorkspace("rsim_slurm_test", false);
    std::ofstream(root_ / "eval" / "suites" / (std::string(kSuite) + ".yaml"))
        << "id: " << kSuite
        << "\ndescription: Transfer-cube suite for the Slurm tests.\nembodiment: aloha\n"
           "tasks: [transfer_cube]\nepisodes: "
        << kEpisodes << "\nbase_seed: 3000\nmax_steps: 300\n";
    rsim::testing::CopySkillWithoutRecords("scripted-aloha-transfer-cube", root_);
    record_ = root_ / "rskills" / "skill" / "eval" / (std::string(kSuite) + ".json");
    setenv("RSIM_ROOT", root_.c_str(), 1);
  }
  void TearDown() override { fs::remove_all(root_); }

  ProcessOutput Rsim(std::vector<std::string> args) {
    args.insert(args.begin(), RSIM_BINARY);
    return RunProcess(args);
  }

  // `rsim submit slurm` of the test suite into OUT; returns {array job, merge job}.
  std::pair<std::string, std::string> Submit(const std::string& out, int shards,
                                             std::vector<std::string> more = {}) {
    std::vector<std::string> args = {"submit",   "slurm",
                                     "--skill",  "skill",
                                     "--suite",  kSuite,
                                     "--shards", std::to_string(shards),
                                     "--out",    (root_ / out).string()};
    args.insert(args.end(), more.begin(), more.end());
    const ProcessOutput p = Rsim(args);
    EXPECT_EQ(p.exit_code, 0) << p.out << p.err;
    const nlohmann::json jobs = ReadJsonFile(root_ / out / "slurm" / "jobs.json");
    return {jobs["array_job"], jobs["merge_job"]};
  }

  // Waits (at most 150 s: a requeued task waits out cred_expire first) for the job to end.
  JobState WaitFor(const std::string& job) {
    for (int i = 0; i < 1500; ++i) {
      const JobState s = StateOf(job);
      if (Finished(s)) return s;
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
    ADD_FAILURE() << "job " << job << " did not end within 150 s: " << StateOf(job).state;
    return {};
  }

  // The suite run once, locally, in one process: what every merge must equal.
  nlohmann::json SingleRun() {
    const auto start = Clock::now();
    const ProcessOutput p =
        Rsim({"eval", "--skill", "skill", "--suite", kSuite, "--out", (root_ / "single").string()});
    EXPECT_EQ(p.exit_code, 0) << p.out << p.err;
    std::cout << "single local run: " << Seconds(start) << " s\n";
    return ReadJsonFile(root_ / "single" / "result.json");
  }

  fs::path root_;
  fs::path record_;
};

// Finished episodes in a journal so far (complete lines after the identity).
int Journaled(const fs::path& journal) {
  std::ifstream in(journal);
  int lines = 0;
  for (std::string line; std::getline(in, line) && !in.eof();) ++lines;
  return std::max(0, lines - 1);
}

TEST_F(SlurmTest, AFourShardArrayMergesIntoTheSingleRunAndRecordsIt) {
  const auto start = Clock::now();
  const auto [array, merge] = Submit("a", 4, {"--record"});
  const JobState merged = WaitFor(merge);
  std::cout << "4-shard array, submit to merged and recorded: " << Seconds(start) << " s\n";
  ASSERT_EQ(merged.state, "COMPLETED") << ReadText(root_ / "a" / "merge.out");
  for (int k = 0; k < 4; ++k) {
    EXPECT_EQ(StateOf(array + "_" + std::to_string(k)).state, "COMPLETED") << "shard " << k;
  }
  const nlohmann::json result = ReadJsonFile(root_ / "a" / "merged.json");
  EXPECT_EQ(result["protocol"]["merged_from_shards"], 4);
  EXPECT_EQ(WithoutTimings(result), WithoutTimings(SingleRun()));
  ASSERT_TRUE(fs::exists(record_)) << ReadText(root_ / "a" / "merge.out");
  EXPECT_EQ(ReadJsonFile(record_), result);
  EXPECT_THAT(ReadText(root_ / "rskills" / "skill" / "rskill.yaml"), HasSubstr(kSuite));
}

TEST_F(SlurmTest, ARequeuedTaskContinuesFromItsJournalAndTheMergeIsUnchanged) {
  const auto [array, merge] = Submit("b", 2);
  const std::string task = array + "_1";
  const fs::path journal = root_ / "b" / "shard-1" / "journal.jsonl";
  // Requeue shard 1 once it has journaled an episode and is still running.
  int journaled_at_requeue = -1;
  for (int i = 0; i < 3000 && journaled_at_requeue < 0; ++i) {
    if (StateOf(task).state == "RUNNING" && Journaled(journal) >= 1) {
      const ProcessOutput requeue = RunProcess({"scontrol", "requeue", task});
      ASSERT_EQ(requeue.exit_code, 0) << requeue.err;
      journaled_at_requeue = Journaled(journal);
      std::cout << "requeued " << task << " with " << journaled_at_requeue << " of "
                << kEpisodes / 2 << " episodes journaled\n";
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  ASSERT_GE(journaled_at_requeue, 1) << "shard 1 was never seen running";
  ASSERT_LT(journaled_at_requeue, kEpisodes / 2) << "shard 1 finished before the requeue";
  const JobState merged = WaitFor(merge);
  ASSERT_EQ(merged.state, "COMPLETED") << ReadText(root_ / "b" / "merge.out");

  const std::string log = ReadText(root_ / "b" / "shard-1" / "slurm.out");
  EXPECT_THAT(log, HasSubstr("rsim shard 1/2: attempt 1"));
  EXPECT_THAT(log, HasSubstr("rsim shard 1/2: attempt 2"));
  EXPECT_THAT(log, HasSubstr("--resume"));
  const nlohmann::json shard = ReadJsonFile(root_ / "b" / "shard-1" / "result.json");
  EXPECT_GE(shard["provenance"]["resumed_episodes"].get<int>(), journaled_at_requeue);
  EXPECT_EQ(WithoutTimings(ReadJsonFile(root_ / "b" / "merged.json")), WithoutTimings(SingleRun()));
}

TEST_F(SlurmTest, AShardThatFailsForGoodFailsTheMergeByNameAndRecordsNothing) {
  const std::string manifest_before = ReadText(root_ / "rskills" / "skill" / "rskill.yaml");
  setenv("RSIM_FAULT_FAIL_SHARD", "2", 1);  // sbatch hands the environment to the jobs
  const auto [array, merge] = Submit("c", 4, {"--record"});
  unsetenv("RSIM_FAULT_FAIL_SHARD");
  const JobState merged = WaitFor(merge);
  EXPECT_EQ(merged.state, "FAILED");
  EXPECT_EQ(StateOf(array + "_2").state, "FAILED");
  EXPECT_EQ(StateOf(array + "_1").state, "COMPLETED");
  const std::string log = ReadText(root_ / "c" / "merge.out");
  EXPECT_THAT(log, HasSubstr((root_ / "c" / "shard-2" / "result.json").string() +
                             ": error: no shard result: the shard did not finish"));
  EXPECT_THAT(log, HasSubstr("its log: " + (root_ / "c" / "shard-2" / "slurm.out").string()));
  EXPECT_THAT(ReadText(root_ / "c" / "shard-2" / "slurm.out"),
              HasSubstr("fault injected (RSIM_FAULT_FAIL_SHARD)"));
  EXPECT_FALSE(fs::exists(root_ / "c" / "merged.json"));
  EXPECT_FALSE(fs::exists(record_));
  EXPECT_EQ(ReadText(root_ / "rskills" / "skill" / "rskill.yaml"), manifest_before);
}

TEST_F(SlurmTest, ASlurmNightlyPagesTheMergedResultsAfterEveryMergeJob) {
  const fs::path night = root_ / "nightly";
  const ProcessOutput p = Rsim({"nightly", "--slurm", "--out", night.string(), "--skill", "skill",
                                "--shards", "2", "--no-videos"});
  ASSERT_EQ(p.exit_code, 0) << p.out << p.err;
  EXPECT_THAT(p.out, HasSubstr("nightly --slurm: 1 suite runs submitted; report job "));
  const nlohmann::json jobs = ReadJsonFile(night / "slurm" / "jobs.json");
  const JobState report = WaitFor(jobs["report_job"]);
  ASSERT_EQ(report.state, "COMPLETED") << ReadText(night / "report.out");
  const nlohmann::json summary = ReadJsonFile(night / "summary.json");
  ASSERT_EQ(summary["runs"].size(), 1u) << summary.dump(2);
  const nlohmann::json merged = ReadJsonFile(night / "skill" / kSuite / "merged.json");
  EXPECT_EQ(summary["runs"][0]["suite"], kSuite);
  EXPECT_EQ(summary["runs"][0]["episodes"], kEpisodes);
  EXPECT_EQ(summary["runs"][0]["score"], merged["summary"]["score"]);
  EXPECT_EQ(summary["runs"][0]["gate"], "no recorded baseline for this suite");
  EXPECT_TRUE(fs::exists(night / "index.html"));
}

}  // namespace
}  // namespace rsim::eval
