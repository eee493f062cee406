#pragma once

// Regression gates. Static: a skill's manifest is valid, its embodiment resolves to an rsim scene
// and it passes the compatibility check there. Dynamic: a fresh run of a recorded suite on the
// same seeds, compared with the recorded per-episode outcomes (exact one-sided McNemar test on
// the discordant pairs) and with the recorded rate (disjoint 95 % Wilson intervals), or, for a
// suite scored by average max reward, with the recorded per-episode rewards (exact sign test);
// it fails only on a statistically real drop. Baselines recorded with other scene, suite or weight
// hashes or another MuJoCo version are flagged as not comparable, never silently compared.

#include <string>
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
