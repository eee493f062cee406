#include "eval/gate.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

#include "eval/eval_command.h"
#include "eval/gate_command.h"
#include "tests/temp_path.h"

namespace rsim::eval {
namespace {

namespace fs = std::filesystem;
using ::testing::AllOf;
using ::testing::HasSubstr;

TEST(GateStatisticsTest, McNemarExactValues) {
  EXPECT_DOUBLE_EQ(McNemarOneSidedP(0, 0), 1.0);
  EXPECT_NEAR(McNemarOneSidedP(5, 0), 1.0 / 32, 1e-12);
  EXPECT_NEAR(McNemarOneSidedP(3, 1), 5.0 / 16, 1e-12);  // P(X >= 3), X ~ Bin(4, 1/2)
  EXPECT_NEAR(McNemarOneSidedP(0, 4), 1.0, 1e-12);
}

// Simulated paired outcomes: per episode, a latent difficulty shared by both runs (the same
// seed), then each run succeeds with its own rate. `correlation` is the probability that the
// fresh run repeats the recorded outcome.
std::pair<std::vector<bool>, std::vector<bool>> Simulate(std::mt19937_64& rng, int n, double p_old,
                                                         double p_new, double correlation) {
  std::bernoulli_distribution old_run(p_old), new_run(p_new), repeat(correlation);
  std::vector<bool> a(n), b(n);
  for (int i = 0; i < n; ++i) {
    a[i] = old_run(rng);
    // Repeating is only allowed where it keeps the fresh rate unchanged in expectation.
    b[i] = (p_new == p_old && repeat(rng)) ? a[i] : new_run(rng);
  }
  return {a, b};
}

TEST(GateStatisticsTest, FalseAlarmRateOnUnchangedPoliciesIsAtMostAlpha) {
  std::mt19937_64 rng(12345);
  for (double p : {0.5, 0.8, 0.9}) {
    for (double correlation : {0.0, 0.5}) {
      int alarms = 0;
      const int runs = 2000;
      for (int r = 0; r < runs; ++r) {
        auto [a, b] = Simulate(rng, 50, p, p, correlation);
        alarms += ComparePaired(a, b).regression;
      }
      const double rate = static_cast<double>(alarms) / runs;
      EXPECT_LE(rate, kGateAlpha) << "p " << p << " correlation " << correlation;
      std::cout << "false alarms, p=" << p << " correlation=" << correlation << ": " << rate
                << '\n';
    }
  }
}

TEST(GateStatisticsTest, PowerAgainstATwentyFivePointDropAtFiftyPairedEpisodes) {
  // A policy that loses 25 points: each recorded success fails with probability 0.25 / 0.8.
  std::mt19937_64 rng(777);
  const int runs = 2000;
  int detected = 0;
  for (int r = 0; r < runs; ++r) {
    std::bernoulli_distribution old_run(0.8), lose(0.25 / 0.8);
    std::vector<bool> a(50), b(50);
    for (int i = 0; i < 50; ++i) {
      a[i] = old_run(rng);
      b[i] = a[i] && !lose(rng);
    }
    detected += ComparePaired(a, b).regression;
  }
  const double power = static_cast<double>(detected) / runs;
  std::cout << "power against 0.80 -> 0.55 at 50 paired episodes: " << power << '\n';
  EXPECT_GE(power, 0.99);
}

// Per-episode max rewards in [0, 1] of a policy whose episodes vary around `mean`, and a fresh
// run of the same seeds: the same episode plus its own noise of `spread`, shifted by `shift`.
std::pair<std::vector<double>, std::vector<double>> SimulateRewards(std::mt19937_64& rng, int n,
                                                                    double mean, double spread,
                                                                    double shift) {
  std::normal_distribution<double> episode(mean, 0.2), noise(0.0, spread);
  std::vector<double> a(n), b(n);
  for (int i = 0; i < n; ++i) {
    const double base = episode(rng);
    a[i] = std::clamp(base + noise(rng), 0.0, 1.0);
    b[i] = std::clamp(base + noise(rng) + shift, 0.0, 1.0);
  }
  return {a, b};
}

TEST(GateStatisticsTest, RewardSignTestIgnoresTiesAndNamesTheNumbers) {
  const std::vector<double> recorded = {0.9, 0.8, 0.7, 0.95, 0.6};
  const PairedScoreVerdict same = ComparePairedScores(recorded, recorded);
  EXPECT_FALSE(same.regression);
  EXPECT_EQ(same.worse, 0);
  EXPECT_EQ(same.p_value, 1.0);
  // within the tolerance: ties, not drops
  std::vector<double> nudged = recorded;
  for (double& r : nudged) r -= 0.5 * kScoreTolerance;
  EXPECT_EQ(ComparePairedScores(recorded, nudged).worse, 0);
  // every episode 0.2 lower: 5 of 5 worse, p = 1/32 < 0.05
  std::vector<double> dropped = recorded;
  for (double& r : dropped) r -= 0.2;
  const PairedScoreVerdict v = ComparePairedScores(recorded, dropped);
  EXPECT_TRUE(v.regression);
  EXPECT_EQ(v.worse, 5);
  EXPECT_DOUBLE_EQ(v.p_value, 1.0 / 32);
  EXPECT_THAT(v.reason, AllOf(HasSubstr("average max reward recorded 0.79, fresh 0.59"),
                              HasSubstr("5 lower by more than 0.01, 0 higher"),
                              HasSubstr("sign test p = 0.03125")));
}

TEST(GateStatisticsTest, RewardFalseAlarmRateIsAtMostAlphaAndADropIsFound) {
  std::mt19937_64 rng(4242);
  const int runs = 2000;
  for (const double spread : {0.0, 0.05, 0.2}) {
    int alarms = 0;
    for (int r = 0; r < runs; ++r) {
      auto [a, b] = SimulateRewards(rng, 50, 0.7, spread, 0.0);
      alarms += ComparePairedScores(a, b).regression;
    }
    const double rate = static_cast<double>(alarms) / runs;
    EXPECT_LE(rate, kGateAlpha) << "spread " << spread;
    std::cout << "reward false alarms, noise " << spread << ": " << rate << '\n';
  }
  // a policy 0.1 worse per episode, with episode noise of 0.1: found nearly always at 50 pairs
  int detected = 0;
  for (int r = 0; r < runs; ++r) {
    auto [a, b] = SimulateRewards(rng, 50, 0.7, 0.1, -0.1);
    detected += ComparePairedScores(a, b).regression;
  }
  const double power = static_cast<double>(detected) / runs;
  std::cout << "reward power against a 0.1 drop at 50 paired episodes: " << power << '\n';
  EXPECT_GE(power, 0.95);
}

// A suite scored by coverage (rsim_pusht) is gated on per-episode max coverage: diffusion-pusht's
// recorded baseline against a policy that holds still (lower on every seed) and against the
// scripted expert (higher on every seed), in a workspace of their own.
TEST(GateRewardTest, CoverageSuiteIsGatedOnPerEpisodeMaxCoverage) {
  const fs::path src = RSIM_SOURCE_DIR;
  // A workspace of its own: the skill's record is edited here, never the source tree's.
  const fs::path root = rsim::testing::UniqueTempPath("rsim_gate_reward");
  fs::create_directories(root / "eval" / "suites");
  fs::create_directories(root / "rskills");
  fs::create_directories(root / "embodiments");
  fs::copy(src / "embodiments" / "pusht", root / "embodiments" / "pusht",
           fs::copy_options::recursive);
  fs::copy(src / "eval" / "suites" / "rsim_pusht.yaml",
           root / "eval" / "suites" / "rsim_pusht.yaml");
  fs::copy(src / "rskills" / "diffusion-pusht", root / "rskills" / "diffusion-pusht",
           fs::copy_options::recursive);
  Workspace ws;
  ws.root = root;
  auto gate = [&](const std::string& policy) {
    GateOptions o;
    o.skill = "diffusion-pusht";
    o.dynamic = true;
    o.episodes = 6;
    o.policy = policy;
    o.jobs = 2;
    std::ostringstream out, err;
    const int code = GateCommand(ws, o, out, err);
    return std::make_pair(code, out.str() + err.str());
  };
  const auto [held, held_report] = gate("hold");
  EXPECT_EQ(held, 1) << held_report;
  EXPECT_THAT(
      held_report,
      AllOf(HasSubstr("FAIL diffusion-pusht  dynamic: rsim_pusht"),
            HasSubstr("statistically real drop (exact sign test on per-episode max reward): "
                      "average max reward recorded"),
            HasSubstr("6 lower by more than 0.01, 0 higher"), HasSubstr("sign test p = 0.015625")));
  const auto [expert, expert_report] = gate("scripted");
  EXPECT_EQ(expert, 0) << expert_report;
  EXPECT_THAT(expert_report, HasSubstr("0 lower by more than 0.01, 6 higher"));
  fs::remove_all(root);
}

// Two runs of three episodes that differ only in the digest of episode 1.
nlohmann::json RunWithDigests(const std::string& digest_of_episode_1) {
  nlohmann::json run = {{"suite", "rsim_s"},
                        {"summary", {{"score_metric", "success_rate"}}},
                        {"provenance", {{"mujoco_version", "3.17.0"}}},
                        {"episodes", nlohmann::json::array()}};
  for (int i = 0; i < 3; ++i) {
    run["episodes"].push_back({{"task", "t"},
                               {"index", i},
                               {"success", true},
                               {"max_reward", 1.0},
                               {"digest", i == 1 ? digest_of_episode_1 : "00000000000000aa"}});
  }
  return run;
}

TEST(GateTest, AReplayThatIsNotBitIdenticalIsADriftNamingItsEpisodes) {
  const nlohmann::json recorded = RunWithDigests("00000000000000bb");
  const SuiteVerdict same = JudgeAgainstRecord(recorded, recorded, "skill", true);
  EXPECT_EQ(same.verdict, Verdict::kPass) << same.Message();
  const SuiteVerdict drift =
      JudgeAgainstRecord(recorded, RunWithDigests("00000000000000cc"), "skill", true);
  EXPECT_EQ(drift.verdict, Verdict::kDrifted);
  EXPECT_EQ(drift.Message(),
            "record drifted: re-record in this change: rsim_s: 1 of 3 replayed episodes differ "
            "from the record (t #1); the record names no behavioural fingerprint; re-record with "
            "rsim eval --skill skill --suite rsim_s --record");
  // Another renderer's pixels differ: compared statistically, and the reason says why not for bits.
  nlohmann::json on_gpu = RunWithDigests("00000000000000cc");
  on_gpu["provenance"]["gl_renderer"] = "NVIDIA H100/PCIe/SSE2";
  const SuiteVerdict gpu = JudgeAgainstRecord(recorded, on_gpu, "skill", true);
  EXPECT_EQ(gpu.verdict, Verdict::kPass);
  EXPECT_THAT(gpu.reason, HasSubstr("not replayed for bits: recorded with renderer '', this run "
                                    "used 'NVIDIA H100/PCIe/SSE2'"));
  // A candidate policy is compared statistically, never for bits.
  EXPECT_EQ(
      JudgeAgainstRecord(recorded, RunWithDigests("00000000000000cc"), "skill", false).verdict,
      Verdict::kPass);
}

// A record names the kernel path and fingerprints that computed it: a replay on another path is
// refused with the reason, never reported as a drift, and a drift says which fingerprint moved.
TEST(GateTest, KernelPathAndFingerprintsExplainWhyAReplayCannotMatch) {
  nlohmann::json recorded = RunWithDigests("00000000000000bb");
  recorded["provenance"]["kernel_path"] = "neon";  // no x86 CPU has it, and no build of rsim
  recorded["provenance"]["fingerprint"] = {{"executor", "1111"}, {"physics", "2222"}};
  nlohmann::json fresh = RunWithDigests("00000000000000cc");
  fresh["provenance"]["kernel_path"] = "avx2";
  fresh["provenance"]["fingerprint"] = {{"executor", "3333"}, {"physics", "2222"}};
  const SuiteVerdict lacking = JudgeAgainstRecord(recorded, fresh, "skill", true);
  EXPECT_EQ(lacking.verdict, Verdict::kNotComparable);
  EXPECT_THAT(lacking.Message(),
              HasSubstr("baseline not comparable: recorded on kernel path neon, which this CPU "
                        "lacks (it offers scalar"));
  EXPECT_THAT(lacking.reason, HasSubstr("replay it on a CPU with neon; re-record with rsim eval "
                                        "--skill skill --suite rsim_s --record"));
  // A candidate policy is not replayed for bits: the kernel path does not matter to it.
  EXPECT_EQ(JudgeAgainstRecord(recorded, fresh, "skill", false).verdict, Verdict::kPass);

  recorded["provenance"]["kernel_path"] = "scalar";
  const SuiteVerdict chosen = JudgeAgainstRecord(recorded, fresh, "skill", true);
  EXPECT_EQ(chosen.verdict, Verdict::kNotComparable);
  EXPECT_THAT(chosen.reason, HasSubstr("recorded on kernel path scalar, this run used avx2 "
                                       "(RSIM_ISA): unset RSIM_ISA or set RSIM_ISA=scalar"));

  recorded["provenance"]["kernel_path"] = "avx2";
  const SuiteVerdict drift = JudgeAgainstRecord(recorded, fresh, "skill", true);
  EXPECT_EQ(drift.verdict, Verdict::kDrifted);
  EXPECT_THAT(drift.reason, HasSubstr("(t #1); the executor computes other bits than the record's "
                                      "build (fingerprint 1111 recorded, 3333 now); re-record"));
  // avx512 computes avx2's bits (nn::BitsOf): a record of either replays on the other, so this
  // is the same drift, not a refusal, and the other way round too.
  fresh["provenance"]["kernel_path"] = "avx512";
  EXPECT_EQ(JudgeAgainstRecord(recorded, fresh, "skill", true).verdict, Verdict::kDrifted);
  std::swap(recorded["provenance"]["kernel_path"], fresh["provenance"]["kernel_path"]);
  EXPECT_EQ(JudgeAgainstRecord(recorded, fresh, "skill", true).verdict, Verdict::kDrifted);
  recorded["provenance"]["kernel_path"] = fresh["provenance"]["kernel_path"] = "avx2";
  fresh["provenance"]["fingerprint"]["executor"] = "1111";
  EXPECT_THAT(JudgeAgainstRecord(recorded, fresh, "skill", true).reason,
              HasSubstr("the executor and physics fingerprints match the record's, so the change "
                        "is in code they do not probe"));

  // Mesa's version is part of the renderer: another one is compared statistically only.
  recorded["provenance"]["gl_renderer"] = fresh["provenance"]["gl_renderer"] = "llvmpipe";
  recorded["provenance"]["gl_version"] = "4.5 (Core Profile) Mesa 22.3.6";
  fresh["provenance"]["gl_version"] = "4.5 (Core Profile) Mesa 24.2.8";
  const SuiteVerdict mesa = JudgeAgainstRecord(recorded, fresh, "skill", true);
  EXPECT_EQ(mesa.verdict, Verdict::kPass);
  EXPECT_THAT(mesa.reason, HasSubstr("not replayed for bits: recorded with renderer 'llvmpipe, "
                                     "4.5 (Core Profile) Mesa 22.3.6'"));
}

TEST(GateTest, JunitXmlListsCasesAndFailures) {
  const std::string xml = JunitXml({{"a", "static: manifest valid", true, false, ""},
                                    {"a", "dynamic: s", false, false, "drop <50%>"}});
  EXPECT_THAT(xml, AllOf(HasSubstr("tests=\"2\" failures=\"1\""),
                         HasSubstr("<testcase classname=\"a\" name=\"static: manifest valid\"/>"),
                         HasSubstr("<failure message=\"drop &lt;50%&gt;\">")));
}

// End to end on a private workspace: a recorded baseline of the scripted expert, then the
// unchanged policy (passes), an expert weakened by about 25 points (fails), and a manifest
// whose action shape does not fit (fails statically).
class GateEndToEndTest : public ::testing::Test {
 protected:
  // The recorded baseline is made once per process (in SetUp, so that a failure fails the test
  // rather than skipping it); a test that changes the skill restores it in TearDown.
  void SetUp() override {
    if (root_.empty()) MakeWorkspace();
  }
  static void MakeWorkspace() {
    const fs::path src = RSIM_SOURCE_DIR;
    root_ = rsim::testing::MakeTempWorkspace("rsim_gate_test", false);
    std::ofstream(root_ / "eval" / "suites" / "rsim_gate_transfer.yaml")
        << "id: rsim_gate_transfer\ndescription: Gate test suite.\nembodiment: aloha\n"
           "tasks: [transfer_cube]\nepisodes: 40\nbase_seed: 3000\nmax_steps: 300\n";
    fs::copy(src / "rskills" / "scripted-aloha-transfer-cube", root_ / "rskills" / "skill",
             fs::copy_options::recursive);
    // Start from a skill with no records: drop the in-tree eval files and scores.
    fs::remove_all(root_ / "rskills" / "skill" / "eval");
    const fs::path manifest = root_ / "rskills" / "skill" / "rskill.yaml";
    std::ifstream in(manifest);
    std::stringstream text;
    text << in.rdbuf();
    const std::string yaml = text.str();
    std::ofstream(manifest) << yaml.substr(0, yaml.find("benchmarks:")) << "benchmarks: {}\n";
    ws_.root = root_;
    EvalOptions record{.skill = "skill",
                       .suite = "rsim_gate_transfer",
                       .jobs = 2,
                       .record = true,
                       .progress_bar = false};
    std::ostringstream out, err;
    RunEvaluation(ws_, record, out, err);
    fs::copy(root_ / "rskills" / "skill", root_ / "pristine", fs::copy_options::recursive);
  }
  static void TearDownTestSuite() { fs::remove_all(root_); }
  void TearDown() override {
    fs::remove_all(root_ / "rskills" / "skill");
    fs::copy(root_ / "pristine", root_ / "rskills" / "skill", fs::copy_options::recursive);
  }

  std::pair<int, std::string> Gate(GateOptions o) {
    o.skill = "skill";
    o.jobs = 2;
    o.junit = (root_ / "junit.xml").string();
    std::ostringstream out, err;
    const int code = GateCommand(ws_, o, out, err);
    return {code, out.str()};
  }

  static fs::path root_;
  static Workspace ws_;
};
fs::path GateEndToEndTest::root_;
Workspace GateEndToEndTest::ws_;

TEST_F(GateEndToEndTest, PassesUnchangedFailsWeakenedAndWrongShape) {
  auto [unchanged, report] = Gate({.dynamic = true});
  EXPECT_EQ(unchanged, 0) << report;
  EXPECT_THAT(
      report,
      HasSubstr(
          "PASS skill  dynamic: rsim_gate_transfer  (no real drop (exact McNemar + Wilson 95%): "
          "recorded 40/40, fresh 40/40"));
  EXPECT_TRUE(fs::is_regular_file(root_ / "junit.xml"));

  auto [weakened, why] = Gate({.dynamic = true, .policy = "scripted_weakened"});
  EXPECT_EQ(weakened, 1) << why;
  EXPECT_THAT(why, AllOf(HasSubstr("FAIL skill  dynamic: rsim_gate_transfer"),
                         HasSubstr("statistically real drop")));
  std::ifstream junit(root_ / "junit.xml");
  std::stringstream xml;
  xml << junit.rdbuf();
  EXPECT_THAT(xml.str(), HasSubstr("failures=\"1\""));

  // An action-shape mismatch: the manifest now asks for 7 joint-position DoFs on ALOHA's 14.
  const fs::path manifest = root_ / "rskills" / "skill" / "rskill.yaml";
  std::ifstream in(manifest);
  std::stringstream text;
  text << in.rdbuf();
  std::string yaml = text.str();
  yaml.replace(yaml.find("  - kind: joint_position"), 24, "  - kind: joint_position\n    n_dof: 7");
  std::ofstream(manifest) << yaml;
  auto [shape, mismatch] = Gate({});
  EXPECT_EQ(shape, 1);
  EXPECT_THAT(mismatch,
              HasSubstr("FAIL skill  static: compatibility on aloha  (actuators_required[0] "
                        "joint_position: n_dof; expected 7; found 14"));
}

TEST_F(GateEndToEndTest, StaleBaselineIsFlaggedNotCompared) {
  std::ofstream(root_ / "rskills" / "skill" / "expert.yaml", std::ios::app) << "# changed\n";
  auto [code, report] = Gate({.dynamic = true, .episodes = 4});
  EXPECT_EQ(code, 1);
  EXPECT_THAT(report,
              HasSubstr("baseline not comparable: the policy weights changed since the recording"));
}

}  // namespace
}  // namespace rsim::eval
