#include "eval/gate.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "eval/rollout.h"

namespace rsim::eval {
namespace {

std::string Escape(const std::string& s) {
  std::string out;
  for (char ch : s) {
    switch (ch) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += ch;
    }
  }
  return out;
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
    x << "    <testcase classname=\"" << Escape(c.skill) << "\" name=\"" << Escape(c.name) << "\"";
    if (c.passed && !c.skipped) {
      x << "/>\n";
      continue;
    }
    x << ">\n";
    if (c.skipped) x << "      <skipped message=\"" << Escape(c.message) << "\"/>\n";
    if (!c.passed) {
      x << "      <failure message=\"" << Escape(c.message) << "\">" << Escape(c.message)
        << "</failure>\n";
    }
    x << "    </testcase>\n";
  }
  x << "  </testsuite>\n</testsuites>\n";
  return x.str();
}

}  // namespace rsim::eval
