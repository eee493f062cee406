// The built rsim as a child process, killed the ways a nightly job dies: a policy call that never
// returns (the watchdog stops the process), SIGKILL at seeded random points of a run and of its
// --record write-back, the fault switch RSIM_FAULT_ABORT_AT across the whole write path, and
// SIGINT. After each: rskill.yaml and the eval JSON are old or complete new, and `--resume`
// reaches the uninterrupted run's result (timings aside).

#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <thread>
#include <utility>
#include <vector>

#include "eval/fault_injection.h"
#include "eval/interrupt.h"
#include "eval/journal.h"
#include "eval/results.h"
#include "eval/watchdog.h"
#include "eval/writeback.h"
#include "tests/temp_path.h"

namespace rsim::eval {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using Env = std::vector<std::pair<std::string, std::string>>;

const fs::path kRoot = RSIM_SOURCE_DIR;
constexpr const char* kSuite = "rsim_test_transfer";

int ExitCode(int status) {
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

// Timings and what derives from them (budget violations) differ between any two runs.
nlohmann::json WithoutTimings(nlohmann::json j) {
  for (auto& e : j["episodes"]) {
    e.erase("timings_ms");
    e.erase("budget_violations");
  }
  j.erase("provenance");
  for (nlohmann::json* agg : {&j["summary"]}) {
    agg->erase("step_ms");
    agg->erase("budget_violations");
    agg->erase("wall_s");
    agg->erase("episodes_per_s");
    for (auto& [task, t] : (*agg)["per_task"].items()) {
      t.erase("step_ms");
      t.erase("budget_violations");
    }
  }
  j["protocol"].erase("jobs");
  return j;
}

class ChildProcessTest : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = rsim::testing::MakeTempWorkspace("rsim_child_test", true);
    std::ofstream(root_ / "eval" / "suites" / (std::string(kSuite) + ".yaml"))
        << "id: " << kSuite
        << "\ndescription: Short transfer-cube suite for tests.\nembodiment: aloha\n"
           "tasks: [transfer_cube]\nepisodes: 6\nbase_seed: 2000\nmax_steps: 300\n";
    std::ofstream(root_ / "eval" / "suites" / "rsim_test_long.yaml")
        << "id: rsim_test_long\ndescription: A long suite to interrupt.\nembodiment: aloha\n"
           "tasks: [transfer_cube]\nepisodes: 400\nbase_seed: 2000\nmax_steps: 300\n";
    fs::copy(kRoot / "rskills" / "scripted-aloha-transfer-cube", root_ / "rskills" / "skill",
             fs::copy_options::recursive);
    fs::remove_all(root_ / "rskills" / "skill" / "eval");
    manifest_ = root_ / "rskills" / "skill" / "rskill.yaml";
    record_ = root_ / "rskills" / "skill" / "eval" / (std::string(kSuite) + ".json");
  }
  void TearDown() override { fs::remove_all(root_); }

  // Starts `rsim ARGS` on this workspace, stdout and stderr into LOG.{out,err}.
  pid_t Spawn(const std::vector<std::string>& args, const Env& env, const std::string& log) {
    const std::string out = (root_ / (log + ".out")).string();
    const std::string err = (root_ / (log + ".err")).string();
    std::vector<std::string> argv = {RSIM_BINARY};
    argv.insert(argv.end(), args.begin(), args.end());
    const pid_t pid = fork();
    if (pid == 0) {
      setenv("RSIM_ROOT", root_.c_str(), 1);
      for (const auto& [k, v] : env) setenv(k.c_str(), v.c_str(), 1);
      const int o = ::open(out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      const int e = ::open(err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      ::dup2(o, STDOUT_FILENO);
      ::dup2(e, STDERR_FILENO);
      std::vector<char*> raw;
      for (auto& a : argv) raw.push_back(a.data());
      raw.push_back(nullptr);
      ::execv(raw[0], raw.data());
      ::_exit(127);
    }
    return pid;
  }
  int Wait(pid_t pid) {
    int status = 0;
    waitpid(pid, &status, 0);
    return ExitCode(status);
  }
  int Rsim(const std::vector<std::string>& args, const Env& env = {},
           const std::string& log = "rsim") {
    return Wait(Spawn(args, env, log));
  }
  std::string Log(const std::string& name) { return ReadFile(root_ / name); }

  std::vector<std::string> EvalArgs(const std::string& out, std::vector<std::string> more = {}) {
    std::vector<std::string> args = {
        "eval", "--skill", "skill", "--suite", kSuite, "--out", (root_ / out).string()};
    args.insert(args.end(), more.begin(), more.end());
    return args;
  }
  // Finished episodes in OUT/journal.jsonl so far (complete lines after the identity).
  int Journaled(const std::string& out) {
    std::ifstream in(root_ / out / "journal.jsonl");
    int lines = 0;
    for (std::string line; std::getline(in, line) && !in.eof();) ++lines;
    return std::max(0, lines - 1);
  }
  // Waits (up to 60 s) until the child has journaled `episodes` episodes or has ended.
  void WaitForJournal(pid_t pid, const std::string& out, int episodes) {
    for (int i = 0; i < 6000 && Journaled(out) < episodes; ++i) {
      if (waitpid(pid, nullptr, WNOHANG) == pid) return;
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
  }
  nlohmann::json Result(const std::string& out) {
    return ReadJsonFile(root_ / out / "result.json");
  }

  // After a crash of `rsim eval --record`: each file is old or complete new, and a new score
  // never stands beside an old record. Restores the old state.
  // Returns 0 (both old), 1 (new record, old manifest) or 2 (both new).
  int ExpectOldOrNewThenRestore(const std::string& old_manifest, const std::string& old_record,
                                const std::string& what) {
    const std::string m = ReadFile(manifest_), r = ReadFile(record_);
    bool record_new = false;
    if (r != old_record) {
      const nlohmann::json j = nlohmann::json::parse(r, nullptr, false);
      EXPECT_FALSE(j.is_discarded()) << what << ": torn eval JSON (" << r.size() << " bytes)";
      EXPECT_EQ(j["episodes"].size(), 6u) << what;
      EXPECT_EQ(j["summary"]["score"], 1.0) << what;
      record_new = true;
    }
    if (m != old_manifest) {
      EXPECT_EQ(m, WithBenchmark(old_manifest, kSuite, 1.0)) << what << ": torn rskill.yaml";
      EXPECT_TRUE(record_new) << what << ": a new score beside the old record";
    }
    std::ofstream(manifest_, std::ios::binary | std::ios::trunc) << old_manifest;
    std::ofstream(record_, std::ios::binary | std::ios::trunc) << old_record;
    return (record_new ? 1 : 0) + (m != old_manifest ? 1 : 0);
  }
  // An earlier record of 0.5, so that old and new differ in both files.
  std::pair<std::string, std::string> OldRecordState() {
    const std::string m = WithBenchmark(ReadFile(manifest_), kSuite, 0.5);
    std::ofstream(manifest_, std::ios::binary | std::ios::trunc) << m;
    EXPECT_EQ(Rsim(EvalArgs("earlier")), 0) << Log("rsim.err");
    nlohmann::json earlier = Result("earlier");
    earlier["summary"]["score"] = 0.5;
    fs::create_directories(record_.parent_path());
    const std::string r = earlier.dump(2) + "\n";
    std::ofstream(record_, std::ios::binary | std::ios::trunc) << r;
    return {m, r};
  }

  fs::path root_, manifest_, record_;
};

TEST_F(ChildProcessTest, WatchdogStopsAHungCallAndResumeFinishesTheRun) {
  // The `hang` policy hangs once, in the episode of seed 2003, then behaves like `hold`.
  const Env env = {{"RSIM_FAULT_HANG_SEED", "2003"},
                   {"RSIM_FAULT_HANG_MARKER", (root_ / "hang.marker").string()}};
  const auto start = std::chrono::steady_clock::now();
  EXPECT_EQ(Rsim(EvalArgs("hung", {"--policy", "hang"}), env, "hung"), kExitWatchdog);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const std::string err = Log("hung.err");
  EXPECT_THAT(err, HasSubstr("rsim eval: watchdog: a policy call has not returned after"));
  EXPECT_THAT(err, HasSubstr("(hard limit 1000 ms + margin 2000 ms)"));
  EXPECT_THAT(err, HasSubstr("episode #3 (seed 2003)"));
  EXPECT_THAT(err, HasSubstr("--resume " + (root_ / "hung").string()));
  EXPECT_LT(seconds, 30);
  EXPECT_FALSE(fs::exists(root_ / "hung" / "result.json"));
  EXPECT_EQ(ReadJournal(root_ / "hung" / "journal.jsonl").episodes.size(), 3u);

  EXPECT_EQ(Rsim({"eval", "--skill", "skill", "--suite", kSuite, "--policy", "hang", "--resume",
                  (root_ / "hung").string()},
                 env, "resumed"),
            0)
      << Log("resumed.err");
  EXPECT_THAT(Log("resumed.out"), HasSubstr("3 of 6 episodes journaled, 3 to run"));
  EXPECT_EQ(Rsim(EvalArgs("reference", {"--policy", "hang"}), env, "reference"), 0);
  EXPECT_EQ(WithoutTimings(Result("hung")), WithoutTimings(Result("reference")));
  EXPECT_EQ(Result("hung")["provenance"]["resumed_episodes"], 3);
}

TEST_F(ChildProcessTest, WatchdogStopsAHungCallOfRsimRun) {
  EXPECT_EQ(Rsim({"run", "--skill", "skill", "--policy", "hang", "--episodes", "2"}, {}, "run"),
            kExitWatchdog);
  EXPECT_THAT(Log("run.err"), HasSubstr("rsim run: watchdog: a policy call has not returned"));
}

TEST_F(ChildProcessTest, SigkillMidRunThenResumeEqualsAnUninterruptedRun) {
  ASSERT_EQ(Rsim(EvalArgs("reference")), 0) << Log("rsim.err");
  const nlohmann::json reference = WithoutTimings(Result("reference"));
  std::mt19937 random(20261212);  // fixed: the same kill points every time
  for (int k = 0; k < 4; ++k) {
    const std::string out = "killed" + std::to_string(k);
    const int after = std::uniform_int_distribution<int>(1, 5)(random);
    const int extra_ms = std::uniform_int_distribution<int>(0, 40)(random);
    const pid_t pid = Spawn(EvalArgs(out, {"--jobs", "2"}), {}, out);
    WaitForJournal(pid, out, after);
    std::this_thread::sleep_for(std::chrono::milliseconds(extra_ms));
    kill(pid, SIGKILL);
    Wait(pid);
    const int journaled = Journaled(out);
    EXPECT_EQ(Rsim(EvalArgs(out, {"--resume"}), {}, out + "_resume"), 0)
        << Log(out + "_resume.err");
    EXPECT_EQ(WithoutTimings(Result(out)), reference)
        << "killed after " << after << " episodes + " << extra_ms << " ms";
    std::printf("SIGKILL %d: after %d episodes + %d ms; %d journaled, resumed\n", k, after,
                extra_ms, journaled);
  }
}

TEST_F(ChildProcessTest, SigkillDuringRecordLeavesOldOrNewFiles) {
  const auto [old_manifest, old_record] = OldRecordState();
  std::mt19937 random(7);
  int states[3] = {0, 0, 0};
  for (int k = 0; k < 6; ++k) {
    const std::string out = "rec" + std::to_string(k);
    // Once every episode is journaled, what is left is the write stage: kill in or near it.
    const int extra_us = std::uniform_int_distribution<int>(0, 30000)(random);
    const pid_t pid = Spawn(EvalArgs(out, {"--record"}), {}, out);
    WaitForJournal(pid, out, 6);
    std::this_thread::sleep_for(std::chrono::microseconds(extra_us));
    kill(pid, SIGKILL);
    Wait(pid);
    ++states[ExpectOldOrNewThenRestore(
        old_manifest, old_record,
        "SIGKILL " + std::to_string(extra_us) + " us after the last episode")];
  }
  std::printf("SIGKILL during --record: %d both old, %d new record only, %d both new\n", states[0],
              states[1], states[2]);
}

TEST_F(ChildProcessTest, FaultSwitchAbortsTheRealBinaryAcrossTheWritePath) {
  const auto [old_manifest, old_record] = OldRecordState();
  // Every 37th step of journal, result.json, eval JSON and manifest writes, in 64-byte chunks.
  int n = 1, aborted = 0;
  for (;; n += 37) {
    const std::string out = "abort" + std::to_string(n);
    const int code =
        Rsim(EvalArgs(out, {"--record"}),
             {{"RSIM_FAULT_ABORT_AT", std::to_string(n)}, {"RSIM_FAULT_CHUNK_BYTES", "64"}}, out);
    if (code == 0) break;
    ASSERT_EQ(code, kExitFaultInjected) << "step " << n << ": " << Log(out + ".err");
    EXPECT_THAT(Log(out + ".err"), HasSubstr("fault injection: stopping at write step " +
                                             std::to_string(n) + " (before "));
    ++aborted;
    if (fs::exists(root_ / out / "journal.jsonl") &&
        fs::file_size(root_ / out / "journal.jsonl") > 0 && Journaled(out) > 0) {
      EXPECT_NO_THROW(ReadJournal(root_ / out / "journal.jsonl")) << "step " << n;
    }
    ExpectOldOrNewThenRestore(old_manifest, old_record, "abort at step " + std::to_string(n));
    ASSERT_LT(n, 5000) << "the write path never completed";
  }
  EXPECT_GE(aborted, 8);
  std::printf("RSIM_FAULT_ABORT_AT: %d aborted runs, the run completes from step %d\n", aborted, n);
}

TEST_F(ChildProcessTest, SigintWritesPartialResultsExits130AndNeverRecords) {
  const std::string before = ReadFile(manifest_);
  const pid_t pid = Spawn({"eval", "--skill", "skill", "--suite", "rsim_test_long", "--out",
                           (root_ / "long").string(), "--record"},
                          {}, "long");
  WaitForJournal(pid, "long", 2);
  kill(pid, SIGINT);
  EXPECT_EQ(Wait(pid), kExitInterrupted) << Log("long.err");
  const nlohmann::json partial = Result("long");
  EXPECT_EQ(partial["partial"], true);
  EXPECT_GE(partial["episodes"].size(), 2u);
  EXPECT_LT(partial["episodes"].size(), 400u);
  EXPECT_EQ(partial["summary"]["episodes"], partial["episodes"].size());
  EXPECT_EQ(ReadJournal(root_ / "long" / "journal.jsonl").episodes.size(),
            partial["episodes"].size());
  EXPECT_THAT(Log("long.out"), HasSubstr("interrupted: "));
  EXPECT_EQ(ReadFile(manifest_), before);
  EXPECT_FALSE(fs::exists(root_ / "rskills" / "skill" / "eval"));

  // rsim run --json: the finished episodes, marked partial.
  const pid_t run = Spawn({"run", "--skill", "skill", "--policy", "slow", "--episodes", "50",
                           "--json", (root_ / "run.json").string()},
                          {{"RSIM_FAULT_SLOW_MS", "1"}}, "run");
  std::this_thread::sleep_for(std::chrono::milliseconds(1500));
  kill(run, SIGINT);
  EXPECT_EQ(Wait(run), kExitInterrupted) << Log("run.err");
  const nlohmann::json j = ReadJsonFile(root_ / "run.json");
  EXPECT_EQ(j["partial"], true);
  EXPECT_LT(j["episodes"].size(), 50u);
  EXPECT_EQ(j["latency"]["per_chunk_ms"], 5.0);
}

}  // namespace
}  // namespace rsim::eval
