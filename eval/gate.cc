#include "eval/gate.h"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <map>
#include <optional>
#include <sstream>

#include "core/strings.h"
#include "eval/rollout.h"
#include "nn/kernel_path.h"

namespace rsim::eval {
namespace {

// A record's scene hashes keyed by the path below the embodiments folder. Records made before the
// embodiment folders moved out of scenes/ key them "scenes/<embodiment>/..."; the files hashed
// are the same.
nlohmann::json SceneHashes(const nlohmann::json& provenance) {
  nlohmann::json out = nlohmann::json::object();
  const nlohmann::json hashes = provenance.value("scene_sha256", nlohmann::json::object());
  for (const auto& [key, sha] : hashes.items()) {
    out[key.starts_with("scenes/") ? key.substr(7) : key] = sha;
  }
  return out;
}

// Why the record's kernel path cannot replay here, or "" when this run used it or another path
// with its bits (nn::BitsOf: avx512 replays avx2's records and avx2 avx512's). Records made
// before kernel paths were named carry none and are not refused.
std::string KernelPathStaleness(const nlohmann::json& recorded, const nlohmann::json& fresh) {
  const std::string path = recorded.value("kernel_path", "");
  const std::string here = fresh.value("kernel_path", "");
  if (path.empty() || path == here) return "";
  const std::optional<nn::KernelPath> known = nn::ParseKernelPath(path);
  const std::optional<nn::KernelPath> running = nn::ParseKernelPath(here);
  if (known && running && nn::BitsOf(*known) == nn::BitsOf(*running)) return "";
  if (!known || !nn::KernelPathSupported(*known)) {
    return "recorded on kernel path " + path + ", which this CPU lacks (it offers " +
           nn::OfferedKernelPaths() + "), so it cannot be replayed here: replay it on a CPU with " +
           path;
  }
  return "recorded on kernel path " + path + ", this run used " + here +
         " (RSIM_ISA): unset RSIM_ISA or set RSIM_ISA=" + path + " to replay it";
}

// What a drift's reason adds about the code that computed it: which behavioural fingerprint
// (nn/executor_fingerprint.h, sim/physics_fingerprint.h) moved, or that none did.
std::string DriftCause(const nlohmann::json& recorded, const nlohmann::json& fresh) {
  const nlohmann::json a = recorded.value("fingerprint", nlohmann::json::object());
  const nlohmann::json b = fresh.value("fingerprint", nlohmann::json::object());
  if (a.empty()) return "the record names no behavioural fingerprint";
  std::string moved;
  for (const char* part : {"executor", "physics"}) {
    const std::string was = a.value(part, ""), now = b.value(part, "");
    if (was == now) continue;
    moved += std::string(moved.empty() ? "" : "; ") + "the " + part +
             " computes other bits than the record's build (fingerprint " + was + " recorded, " +
             now + " now)";
  }
  return moved.empty() ? "the executor and physics fingerprints match the record's, so the "
                         "change is in code they do not probe (a policy, task or rollout)"
                       : moved;
}

// Why a recorded baseline cannot be compared with a fresh run here, or "" when it can.
std::string Staleness(const nlohmann::json& recorded, const nlohmann::json& fresh,
                      bool same_policy) {
  const auto& a = recorded["provenance"];
  const auto& b = fresh["provenance"];
  if (a.value("mujoco_version", "") != b.value("mujoco_version", "")) {
    return "recorded with MuJoCo " + a.value("mujoco_version", "?") + ", this build has " +
           b.value("mujoco_version", "?");
  }
  if (SceneHashes(a) != SceneHashes(b)) return "the scene files changed since the recording";
  if (a.value("suite_sha256", "") != b.value("suite_sha256", "")) {
    return "the suite file changed since the recording";
  }
  // A candidate policy (--policy) is compared with the recorded one on purpose.
  if (same_policy && a.value("policy_weights_sha256", "") != b.value("policy_weights_sha256", "")) {
    return "the policy weights changed since the recording";
  }
  // The skill's own policy is replayed for bits, which needs the record's kernel path.
  if (same_policy) return KernelPathStaleness(a, b);
  return "";
}

// The renderer a run's pixels come from: GL_RENDERER, then GL_VERSION (which names Mesa's
// version) where the result has it.
std::string RendererOf(const nlohmann::json& provenance) {
  std::string renderer = provenance.value("gl_renderer", "");
  if (provenance.contains("gl_version")) renderer += ", " + provenance.value("gl_version", "");
  return renderer;
}

// Whether two runs rendered the same pixels: the same renderer and, where both name it, the
// same GL version (records made before it was named give the renderer only).
bool SameRenderer(const nlohmann::json& a, const nlohmann::json& b) {
  if (a.value("gl_renderer", "") != b.value("gl_renderer", "")) return false;
  return !a.contains("gl_version") || !b.contains("gl_version") ||
         a["gl_version"] == b["gl_version"];
}

// A SuiteVerdict from either paired test (PairedVerdict or PairedScoreVerdict).
template <typename PairedTest>
SuiteVerdict FromPairedTest(const PairedTest& test, std::string statistic, double recorded_score,
                            double fresh_score) {
  return {.verdict = test.regression ? Verdict::kDrop : Verdict::kPass,
          .statistic = std::move(statistic),
          .pairs = test.pairs,
          .worse = test.worse,
          .better = test.better,
          .p_value = test.p_value,
          .recorded_score = recorded_score,
          .fresh_score = fresh_score,
          .reason = test.reason};
}

}  // namespace

double McNemarOneSidedP(int b, int c) {
  const int n = b + c;
  if (n == 0) return 1.0;
  // Sum of C(n, k) / 2^n for k >= b, in log space to stay exact enough for n in the thousands.
  double p = 0;
  for (int k = b; k <= n; ++k) {
    p += std::exp(std::lgamma(n + 1.0) - std::lgamma(k + 1.0) - std::lgamma(n - k + 1.0) -
                  n * std::log(2.0));
  }
  return std::min(1.0, p);
}

PairedVerdict ComparePaired(const std::vector<bool>& recorded, const std::vector<bool>& fresh,
                            double alpha) {
  PairedVerdict v;
  v.pairs = static_cast<int>(std::min(recorded.size(), fresh.size()));
  int recorded_successes = 0, fresh_successes = 0;
  for (int i = 0; i < v.pairs; ++i) {
    recorded_successes += recorded[i];
    fresh_successes += fresh[i];
    v.worse += recorded[i] && !fresh[i];
    v.better += !recorded[i] && fresh[i];
  }
  if (v.pairs == 0) {
    v.reason = "no paired episodes";
    return v;
  }
  v.recorded_rate = static_cast<double>(recorded_successes) / v.pairs;
  v.fresh_rate = static_cast<double>(fresh_successes) / v.pairs;
  // Two tests at alpha / 2 each keep the gate's false-alarm rate at most alpha.
  v.p_value = McNemarOneSidedP(v.worse, v.better);
  const Interval r = WilsonInterval(recorded_successes, v.pairs);
  const Interval f = WilsonInterval(fresh_successes, v.pairs);
  v.wilson_disjoint = f.high < r.low;
  v.regression = v.p_value < alpha / 2 || v.wilson_disjoint;
  std::ostringstream why;
  why << "recorded " << recorded_successes << "/" << v.pairs << ", fresh " << fresh_successes << "/"
      << v.pairs << "; " << v.worse << " episodes got worse, " << v.better
      << " better; one-sided exact McNemar p = " << v.p_value << " (fails below " << alpha / 2
      << "); Wilson 95% recorded [" << r.low << ", " << r.high << "], fresh [" << f.low << ", "
      << f.high << "]" << (v.wilson_disjoint ? " (disjoint)" : "");
  v.reason = why.str();
  return v;
}

PairedScoreVerdict ComparePairedScores(const std::vector<double>& recorded,
                                       const std::vector<double>& fresh, double tolerance,
                                       double alpha) {
  PairedScoreVerdict v;
  v.pairs = static_cast<int>(std::min(recorded.size(), fresh.size()));
  if (v.pairs == 0) {
    v.reason = "no paired episodes";
    return v;
  }
  for (int i = 0; i < v.pairs; ++i) {
    v.recorded_mean += recorded[i];
    v.fresh_mean += fresh[i];
    v.worse += fresh[i] < recorded[i] - tolerance;
    v.better += fresh[i] > recorded[i] + tolerance;
  }
  v.recorded_mean /= v.pairs;
  v.fresh_mean /= v.pairs;
  v.p_value = McNemarOneSidedP(v.worse, v.better);
  v.regression = v.p_value < alpha;
  std::ostringstream why;
  why << "average max reward recorded " << v.recorded_mean << ", fresh " << v.fresh_mean << " over "
      << v.pairs << " paired episodes; " << v.worse << " lower by more than " << tolerance << ", "
      << v.better << " higher; one-sided exact sign test p = " << v.p_value << " (fails below "
      << alpha << ")";
  v.reason = why.str();
  return v;
}

SuiteVerdict JudgeAgainstRecord(const nlohmann::json& recorded, const nlohmann::json& fresh,
                                const std::string& skill, bool same_policy, double alpha) {
  SuiteVerdict v;
  if (const std::string stale = Staleness(recorded, fresh, same_policy); !stale.empty()) {
    v.verdict = Verdict::kNotComparable;
    v.reason = stale + "; re-record with rsim eval --skill " + skill + " --suite " +
               recorded.value("suite", "?") + " --record";
    return v;
  }
  std::map<std::pair<std::string, int>, const nlohmann::json*> recorded_episodes;
  for (const auto& e : recorded["episodes"]) {
    recorded_episodes[{e["task"].get<std::string>(), e["index"].get<int>()}] = &e;
  }
  std::vector<bool> recorded_success, fresh_success;
  std::vector<double> recorded_reward, fresh_reward;
  std::vector<std::string> drifted;
  int replayed = 0;
  // Pixels from another GL renderer (llvmpipe against a GPU) legitimately differ: such a run is
  // compared statistically only, and the reason says so.
  const std::string recorded_renderer = RendererOf(recorded["provenance"]);
  const std::string fresh_renderer = RendererOf(fresh["provenance"]);
  const bool same_renderer = SameRenderer(recorded["provenance"], fresh["provenance"]);
  const bool replay = same_policy && same_renderer;
  for (const auto& e : fresh["episodes"]) {
    const auto it = recorded_episodes.find({e["task"].get<std::string>(), e["index"].get<int>()});
    if (it == recorded_episodes.end()) continue;
    if (replay && it->second->contains("digest")) {
      ++replayed;
      if ((*it->second)["digest"] != e.value("digest", "")) {
        drifted.push_back(e["task"].get<std::string>() + " #" +
                          std::to_string(e["index"].get<int>()));
      }
    }
    recorded_success.push_back((*it->second)["success"].get<bool>());
    fresh_success.push_back(e["success"].get<bool>());
    recorded_reward.push_back((*it->second)["max_reward"].get<double>());
    fresh_reward.push_back(e["max_reward"].get<double>());
  }
  if (!drifted.empty()) {
    v.verdict = Verdict::kDrifted;
    v.statistic = "bit-identical replay";
    v.pairs = replayed;
    v.worse = static_cast<int>(drifted.size());
    std::string episodes;
    for (std::size_t i = 0; i < std::min<std::size_t>(drifted.size(), 8); ++i) {
      episodes += (i > 0 ? ", " : "") + drifted[i];
    }
    if (drifted.size() > 8) episodes += ", ...";
    v.reason = recorded.value("suite", "?") + ": " + std::to_string(drifted.size()) + " of " +
               std::to_string(replayed) + " replayed episodes differ from the record (" + episodes +
               "); " + DriftCause(recorded["provenance"], fresh["provenance"]) +
               "; re-record with rsim eval --skill " + skill + " --suite " +
               recorded.value("suite", "?") + " --record";
    return v;
  }
  if (recorded["summary"].value("score_metric", "success_rate") == "avg_max_reward") {
    const PairedScoreVerdict s =
        ComparePairedScores(recorded_reward, fresh_reward, kScoreTolerance, alpha);
    v = FromPairedTest(s, "exact sign test on per-episode max reward", s.recorded_mean,
                       s.fresh_mean);
  } else {
    const PairedVerdict p = ComparePaired(recorded_success, fresh_success, alpha);
    v = FromPairedTest(p, "exact McNemar + Wilson 95%", p.recorded_rate, p.fresh_rate);
  }
  if (replayed > 0) {
    v.reason += "; " + std::to_string(replayed) + " of " + std::to_string(replayed) +
                " episodes replayed bit-identically";
  } else if (same_policy && !same_renderer) {
    v.reason += "; not replayed for bits: recorded with renderer '" + recorded_renderer +
                "', this run used '" + fresh_renderer + "'";
  }
  return v;
}

std::string SuiteVerdict::Message() const {
  switch (verdict) {
    case Verdict::kPass:
      return "no real drop (" + statistic + "): " + reason;
    case Verdict::kDrop:
      return "statistically real drop (" + statistic + "): " + reason;
    case Verdict::kNotComparable:
      return "baseline not comparable: " + reason;
    case Verdict::kDrifted:
      return "record drifted: re-record in this change: " + reason;
  }
  return reason;
}

std::string SuiteVerdict::Headline() const {
  if (verdict == Verdict::kNotComparable || verdict == Verdict::kDrifted) return reason;
  std::ostringstream line;
  line << std::fixed << std::setprecision(2) << recorded_score << " recorded, " << fresh_score
       << " now over " << pairs << " pairs; " << worse << " worse, " << better
       << " better; p = " << std::setprecision(p_value < 0.01 ? 4 : 2) << p_value << " ("
       << statistic << ")";
  return line.str();
}

std::string_view VerdictName(Verdict verdict) {
  constexpr std::string_view kNames[] = {"pass", "drop", "not comparable", "drifted"};
  return kNames[static_cast<int>(verdict)];
}

std::string JunitXml(const std::vector<GateCase>& cases) {
  int failures = 0, skipped = 0;
  for (const auto& c : cases) {
    failures += !c.passed;
    skipped += c.skipped;
  }
  std::ostringstream x;
  x << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
    << "<testsuites name=\"rsim gate\" tests=\"" << cases.size() << "\" failures=\"" << failures
    << "\" skipped=\"" << skipped << "\">\n"
    << "  <testsuite name=\"rsim gate\" tests=\"" << cases.size() << "\" failures=\"" << failures
    << "\" skipped=\"" << skipped << "\">\n";
  for (const auto& c : cases) {
    x << "    <testcase classname=\"" << EscapeXml(c.skill) << "\" name=\"" << EscapeXml(c.name)
      << "\"";
    if (c.passed && !c.skipped) {
      x << "/>\n";
      continue;
    }
    x << ">\n";
    if (c.skipped) x << "      <skipped message=\"" << EscapeXml(c.message) << "\"/>\n";
    if (!c.passed) {
      x << "      <failure message=\"" << EscapeXml(c.message) << "\">" << EscapeXml(c.message)
        << "</failure>\n";
    }
    x << "    </testcase>\n";
  }
  x << "  </testsuite>\n</testsuites>\n";
  return x.str();
}

}  // namespace rsim::eval
