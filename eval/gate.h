#pragma once

// Regression gates. Static: a skill's manifest is valid, its embodiment resolves to an rsim scene
// and it passes the compatibility check there. Dynamic: a fresh run of a recorded suite on the
// same seeds, compared with the recorded per-episode outcomes (exact one-sided McNemar test on
// the discordant pairs) and with the recorded rate (disjoint 95 % Wilson intervals), or, for a
// suite scored by average max reward, with the recorded per-episode rewards (exact sign test);
// it fails only on a statistically real drop. Baselines recorded with other scene, suite or weight
// hashes or another MuJoCo version are flagged as not comparable, never silently compared.

#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

namespace rsim::eval {

// The significance of the dynamic gate: its false-alarm rate on an unchanged policy is at most
// this (tests/eval/gate_test.cc simulates it).
inline constexpr double kGateAlpha = 0.05;

// P(X >= b) for X ~ Binomial(b + c, 1/2): the one-sided exact McNemar p-value that the fresh run
// is worse, given b pairs (recorded success, fresh failure) and c pairs (the reverse).
double McNemarOneSidedP(int b, int c);

struct PairedVerdict {
  bool regression = false;
  int pairs = 0;
  int worse = 0;   // b: recorded success, fresh failure
  int better = 0;  // c
  double p_value = 1.0;
  double recorded_rate = 0, fresh_rate = 0;
  bool wilson_disjoint = false;  // fresh upper bound below the recorded lower bound
  std::string reason;
};

// Compares paired outcomes (same seeds, same order).
PairedVerdict ComparePaired(const std::vector<bool>& recorded, const std::vector<bool>& fresh,
                            double alpha = kGateAlpha);

// For suites scored by average max reward (rsim_pusht's coverage): the one-sided exact sign
// test on per-episode max rewards, same seeds. An episode counts as worse (better) when its
// fresh reward is below (above) the recorded one by more than `tolerance`; the rest are ties
// and dropped. The p-value is McNemarOneSidedP(worse, better), and a regression is p < alpha.
// The tolerance keeps a numerically different but equal policy (another CPU, a reordered sum)
// from failing on differences no one would call a drop.
inline constexpr double kScoreTolerance = 0.01;

struct PairedScoreVerdict {
  bool regression = false;
  int pairs = 0;
  int worse = 0;
  int better = 0;
  double p_value = 1.0;
  double recorded_mean = 0, fresh_mean = 0;
  std::string reason;
};

PairedScoreVerdict ComparePairedScores(const std::vector<double>& recorded,
                                       const std::vector<double>& fresh,
                                       double tolerance = kScoreTolerance,
                                       double alpha = kGateAlpha);

// The dynamic verdict on a fresh run of a recorded suite: the one function `rsim gate
// --dynamic`, `rsim nightly` and CI's gate_dynamic_* tests call. It first refuses a record made
// on other inputs (MuJoCo version, scene, suite or, when `same_policy`, weight hashes differ, or
// the record's kernel path, nn/kernel_path.h, is not the one this run used, because this CPU
// lacks it or RSIM_ISA chose another: kNotComparable, with what changed). Then it pairs episodes by
// (task, episode index), the fresh run possibly covering only the first N of each task, and tests
// by the suite's score: success rate, ComparePaired (exact McNemar + Wilson, alpha/2 each); a
// bounded per-episode score (avg_max_reward, e.g. coverage), ComparePairedScores (exact sign test
// at alpha). Either way the false-alarm rate on an unchanged policy is at most kGateAlpha. Before
// the statistics, with the skill's own policy, every paired episode whose record holds a digest
// must replay bit-identically (EpisodeResult::digest): otherwise the verdict is kDrifted, naming
// the episodes and whether the executor's or the physics' behavioural fingerprint moved since the
// record, whatever the statistics say. Code that changes results re-records in the same change.
// A run rendered by another GL renderer or GL version than the record's (provenance.gl_renderer,
// gl_version) sees other pixels: it is compared statistically only, and the reason says so.
enum class Verdict { kPass, kDrop, kNotComparable, kDrifted };

struct SuiteVerdict {
  Verdict verdict = Verdict::kPass;
  std::string statistic;  // the test used, e.g. "exact McNemar + Wilson 95%"
  int pairs = 0, worse = 0, better = 0;
  double p_value = 1.0;
  double recorded_score = 0, fresh_score = 0;  // over the paired episodes
  std::string reason;                          // the numbers behind the verdict, one line
  // "no real drop (...): reason", "statistically real drop (...): reason", "baseline not
  // comparable: reason" or "record drifted: re-record in this change ...": what gate, nightly
  // and CI print.
  std::string Message() const;
  // One line for a table cell: "0.71 recorded, 0.70 now over 50 pairs; p = 0.38 (exact sign
  // test on per-episode max reward)", or the staleness reason.
  std::string Headline() const;
};

// `skill` is the skill's folder name, for the re-record command a kNotComparable reason ends
// with. Throws nlohmann::json::exception on a result JSON without the fields rsim eval writes.
SuiteVerdict JudgeAgainstRecord(const nlohmann::json& recorded, const nlohmann::json& fresh,
                                const std::string& skill, bool same_policy,
                                double alpha = kGateAlpha);

std::string_view VerdictName(Verdict verdict);  // "pass", "drop", "not comparable", "drifted"

struct GateCase {
  std::string skill;
  std::string name;  // "static: compatibility on aloha", "dynamic: rsim_aloha_transfer_cube"
  bool passed = true;
  bool skipped = false;
  std::string message;
};

// JUnit XML for CI dashboards.
std::string JunitXml(const std::vector<GateCase>& cases);

}  // namespace rsim::eval
