#include "eval/nightly_page.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <map>
#include <sstream>

#include "core/error.h"
#include "core/strings.h"
#include "eval/results.h"
#include "eval/rollout.h"
#include "eval/writeback.h"

namespace rsim::eval {
namespace {

namespace fs = std::filesystem;

std::string Fixed(double value, int digits) {
  std::ostringstream text;
  text << std::fixed << std::setprecision(digits) << value;
  return text.str();
}

std::string Anchor(const NightlyRun& run) { return run.skill + "--" + run.suite; }

// "pass", "drop", "drifted", "not comparable", "no baseline" or "did not run", and its badge's
// class.
std::pair<std::string, std::string> VerdictLabel(const NightlyRun& run) {
  if (!run.problem.empty()) return {"did not run", "fail"};
  if (!run.verdict) return {"no baseline", "none"};
  const std::string name(VerdictName(run.verdict->verdict));
  if (run.verdict->verdict == Verdict::kPass) return {name, "pass"};
  if (run.verdict->verdict == Verdict::kDrop || run.verdict->verdict == Verdict::kDrifted) {
    return {name, "fail"};
  }
  return {name, "stale"};
}

std::string ReasonOf(const NightlyRun& run) {
  if (!run.problem.empty()) return run.problem;
  if (!run.verdict) return "no recorded baseline for this suite";
  return run.verdict->Headline();
}

constexpr const char* kStyle =
    "body{font:14px/1.45 system-ui,sans-serif;margin:24px auto;max-width:1180px;color:#1d2330;"
    "padding:0 16px}h1{font-size:22px;margin:0 0 4px}h2{font-size:17px;margin:28px 0 8px}"
    "h3{font-size:15px;margin:18px 0 6px}dl.meta{display:grid;grid-template-columns:max-content "
    "1fr;gap:2px 14px;margin:8px 0 16px;color:#444}dl.meta dt{font-weight:600}dl.meta dd{margin:0}"
    "table{border-collapse:collapse;margin:6px 0 12px}th,td{border-bottom:1px solid #e1e4ea;"
    "padding:5px 9px;text-align:left;vertical-align:top}th{background:#f3f5f8;font-weight:600}"
    "td.num{text-align:right;font-variant-numeric:tabular-nums}td.reason{color:#444;"
    "max-width:520px}.badge{display:inline-block;padding:1px 8px;border-radius:10px;"
    "font-size:12px;font-weight:600;color:#fff}.badge.pass{background:#2e8540}.badge.fail{"
    "background:#c62828}.badge.stale{background:#b26a00}.badge.none{background:#7b8494}"
    "details{border:1px solid #e1e4ea;border-radius:6px;padding:6px 12px;margin:10px 0}"
    "summary{cursor:pointer;font-weight:600}tr.failed td{background:#fff4f4}"
    ".videos{display:flex;flex-wrap:wrap;gap:12px}.videos figure{margin:0}"
    "figcaption{font-size:12px;color:#555}.note{color:#666;font-size:12px}";

void WriteHeader(const NightlyHeader& header, const std::vector<NightlyRun>& runs,
                 std::ostringstream& html) {
  const auto failed =
      std::count_if(runs.begin(), runs.end(), [](const auto& r) { return r.failed(); });
  html << "<header><h1>rsim nightly " << EscapeXml(header.date) << "</h1><dl class=\"meta\">"
       << "<dt>revision</dt><dd>" << EscapeXml(header.revision) << "</dd><dt>machine</dt><dd>"
       << EscapeXml(header.machine) << "</dd><dt>renderer</dt><dd>" << EscapeXml(header.renderer)
       << "</dd><dt>wall time</dt><dd>" << FormatSeconds(header.wall_s) << "</dd>"
       << "<dt>suite runs</dt><dd>" << runs.size() << ", " << failed << " failing</dd>"
       << "<dt>command</dt><dd><code>" << EscapeXml(header.command_line) << "</code></dd>"
       << "</dl></header>";
}

void WriteRunsTable(const std::vector<NightlyRun>& runs, std::ostringstream& html) {
  html << "<h2>Suite runs</h2><table id=\"runs\"><thead><tr><th>skill</th><th>suite</th>"
       << "<th>score</th><th>95% interval</th><th>n</th><th>verdict</th><th>reason</th></tr>"
       << "</thead><tbody>";
  for (const NightlyRun& run : runs) {
    const auto [label, badge] = VerdictLabel(run);
    html << "<tr class=\"run\" data-verdict=\"" << badge << "\"><td>" << EscapeXml(run.skill)
         << "</td><td><a href=\"#" << EscapeXml(Anchor(run)) << "\">" << EscapeXml(run.suite)
         << "</a></td>";
    if (run.result.is_null()) {
      html << "<td class=\"num\">-</td><td>-</td><td class=\"num\">0</td>";
    } else {
      const ScoreInterval s = ScoreIntervalOf(run.result);
      html << "<td class=\"num\" title=\"" << s.metric << "\">" << FormatScore(s.score)
           << "</td><td class=\"num\" title=\"" << s.interval << "\">" << FormatScore(s.low)
           << "&ndash;" << FormatScore(s.high) << "</td><td class=\"num\">"
           << run.result["episodes"].size() << "</td>";
    }
    html << "<td><span class=\"badge " << badge << "\">" << label << "</span></td>"
         << "<td class=\"reason\">" << EscapeXml(ReasonOf(run)) << "</td></tr>";
  }
  html << "</tbody></table>";
}

void WriteOutcomes(const nlohmann::json& result, std::ostringstream& html) {
  const nlohmann::json outcomes = result["summary"].value("outcomes", nlohmann::json::object());
  html << "<h3>Outcomes</h3><table class=\"outcomes\"><tr>";
  std::vector<std::string> names;
  for (const Outcome o : kAllOutcomes) names.emplace_back(OutcomeName(o));
  for (const auto& [name, count] : outcomes.items()) {
    if (std::find(names.begin(), names.end(), name) == names.end()) names.push_back(name);
  }
  for (const std::string& name : names) html << "<th>" << EscapeXml(name) << "</th>";
  html << "</tr><tr>";
  for (const std::string& name : names) {
    html << "<td class=\"num\">" << outcomes.value(name, 0) << "</td>";
  }
  html << "</tr></table>";
}

void WriteLatency(const nlohmann::json& result, std::ostringstream& html) {
  const nlohmann::json step = result["summary"].value("step_ms", nlohmann::json::object());
  std::vector<double> call_p50, call_max;
  for (const auto& e : result["episodes"]) {
    const nlohmann::json t = e.value("timings_ms", nlohmann::json::object());
    if (t.contains("policy_call_p50")) call_p50.push_back(t["policy_call_p50"].get<double>());
    if (t.contains("policy_call_max")) call_max.push_back(t["policy_call_max"].get<double>());
  }
  html << "<h3>Latency (ms)</h3><table class=\"latency\"><tr><th>control step p50</th>"
       << "<th>control step p99</th><th>policy call p50 (median episode)</th>"
       << "<th>policy call max (p99 episode)</th><th>physics / render / policy per step</th></tr>"
       << "<tr><td class=\"num\">" << Fixed(step.value("episode_p50", 0.0), 2)
       << "</td><td class=\"num\">" << Fixed(step.value("episode_p99", 0.0), 2)
       << "</td><td class=\"num\">" << Fixed(Percentile(call_p50, 0.5), 2)
       << "</td><td class=\"num\">" << Fixed(Percentile(call_max, 0.99), 2)
       << "</td><td class=\"num\">" << Fixed(step.value("physics", 0.0), 3) << " / "
       << Fixed(step.value("render", 0.0), 3) << " / " << Fixed(step.value("policy", 0.0), 3)
       << "</td></tr></table>";
}

void WriteVideos(const NightlyRun& run, std::ostringstream& html) {
  if (run.videos.empty()) return;
  html << "<h3>Videos</h3><div class=\"videos\">";
  for (const NightlyRun::Video& v : run.videos) {
    html << "<figure><video src=\"" << EscapeXml(v.path)
         << "\" width=\"260\" controls preload=\"none\"></video><figcaption>"
         << (v.failed ? "failed: " : "") << EscapeXml(v.task) << " episode " << v.index
         << "</figcaption></figure>";
  }
  html << "</div>";
}

void WriteEpisodes(const nlohmann::json& result, std::ostringstream& html) {
  html << "<h3>Episodes</h3><table class=\"episodes\"><tr><th>task</th><th>episode</th>"
       << "<th>seed</th><th>outcome</th><th>success</th><th>max reward</th><th>steps</th>"
       << "<th>detail</th></tr>";
  // Failed episodes first: they are what a person opens the drill-down for.
  std::vector<const nlohmann::json*> episodes;
  for (const auto& e : result["episodes"]) episodes.push_back(&e);
  std::stable_partition(episodes.begin(), episodes.end(),
                        [](const nlohmann::json* e) { return !e->value("success", false); });
  for (const nlohmann::json* e : episodes) {
    const bool success = e->value("success", false);
    html << "<tr" << (success ? "" : " class=\"failed\"") << "><td>"
         << EscapeXml(e->value("task", "")) << "</td><td class=\"num\">" << e->value("index", 0)
         << "</td><td class=\"num\">" << e->value("seed", 0) << "</td><td>"
         << EscapeXml(e->value("outcome", "")) << "</td><td>" << (success ? "yes" : "no")
         << "</td><td class=\"num\">" << Fixed(e->value("max_reward", 0.0), 3)
         << "</td><td class=\"num\">" << e->value("steps", 0) << "</td><td>"
         << EscapeXml(e->value("detail", "")) << "</td></tr>";
  }
  html << "</table>";
}

void WriteDrillDowns(const std::vector<NightlyRun>& runs, std::ostringstream& html) {
  html << "<h2>Per suite</h2>";
  for (const NightlyRun& run : runs) {
    const auto [label, badge] = VerdictLabel(run);
    html << "<section class=\"suite\" id=\"" << EscapeXml(Anchor(run)) << "\"><details"
         << (run.failed() ? " open" : "") << "><summary>" << EscapeXml(run.skill) << " / "
         << EscapeXml(run.suite) << " <span class=\"badge " << badge << "\">" << label
         << "</span></summary>";
    if (run.verdict) {
      html << "<p class=\"verdict\">" << EscapeXml(run.verdict->Message()) << "</p>";
    } else {
      html << "<p class=\"verdict\">" << EscapeXml(ReasonOf(run)) << "</p>";
    }
    if (!run.result.is_null()) {
      html << "<p>wall time " << FormatSeconds(run.result["summary"].value("wall_s", 0.0))
           << "</p>";
      WriteOutcomes(run.result, html);
      WriteLatency(run.result, html);
      WriteVideos(run, html);
      WriteEpisodes(run.result, html);
    }
    html << "</details></section>";
  }
}

// One suite's score across nights: the interval as a band, the score as a line.
struct TrendPoint {
  std::string night;
  double score = 0, low = 0, high = 0;
};

std::string TrendChart(const std::vector<TrendPoint>& points) {
  const double w = 520, h = 170, pad = 32;
  auto x = [&](std::size_t i) {
    return pad + (points.size() == 1 ? 0.0
                                     : (w - 2 * pad) * static_cast<double>(i) /
                                           static_cast<double>(points.size() - 1));
  };
  auto y = [&](double v) { return h - pad - (h - 2 * pad) * std::clamp(v, 0.0, 1.0); };
  std::ostringstream svg;
  svg << std::fixed << std::setprecision(1) << "<svg class=\"trend\" width=\"" << w
      << "\" height=\"" << h << "\" viewBox=\"0 0 " << w << " " << h
      << "\" xmlns=\"http://www.w3.org/2000/svg\" role=\"img\"><rect width=\"100%\" "
      << "height=\"100%\" fill=\"#fafbfc\" stroke=\"#d5d9e0\"/>";
  for (const double tick : {0.0, 0.5, 1.0}) {
    svg << "<line x1=\"" << pad << "\" x2=\"" << w - pad << "\" y1=\"" << y(tick) << "\" y2=\""
        << y(tick) << "\" stroke=\"#e4e7ec\"/><text x=\"4\" y=\"" << y(tick) + 4
        << "\" font-size=\"10\">" << Fixed(tick, 1) << "</text>";
  }
  svg << "<polygon class=\"band\" fill=\"#1f77b4\" fill-opacity=\"0.18\" points=\"";
  for (std::size_t i = 0; i < points.size(); ++i) svg << x(i) << "," << y(points[i].high) << " ";
  for (std::size_t i = points.size(); i-- > 0;) svg << x(i) << "," << y(points[i].low) << " ";
  svg << "\"/><polyline fill=\"none\" stroke=\"#1f77b4\" stroke-width=\"2\" points=\"";
  for (std::size_t i = 0; i < points.size(); ++i) svg << x(i) << "," << y(points[i].score) << " ";
  svg << "\"/>";
  for (std::size_t i = 0; i < points.size(); ++i) {
    svg << "<circle cx=\"" << x(i) << "\" cy=\"" << y(points[i].score)
        << "\" r=\"3\" fill=\"#1f77b4\"><title>" << EscapeXml(points[i].night) << ": "
        << FormatScore(points[i].score) << " (" << FormatScore(points[i].low) << "-"
        << FormatScore(points[i].high) << ")</title></circle>";
  }
  svg << "<text x=\"" << pad << "\" y=\"" << h - 8 << "\" font-size=\"10\">"
      << EscapeXml(points.front().night) << "</text><text x=\"" << w - pad << "\" y=\"" << h - 8
      << "\" font-size=\"10\" text-anchor=\"end\">" << EscapeXml(points.back().night)
      << "</text></svg>";
  return svg.str();
}

nlohmann::json SummaryJson(const NightlyHeader& header, const std::vector<NightlyRun>& runs) {
  nlohmann::json summary = {{"provenance", BaseProvenance(header.command_line)},
                            {"date", header.date},
                            {"renderer", header.renderer},
                            {"wall_s", header.wall_s},
                            {"runs", nlohmann::json::array()}};
  for (const NightlyRun& run : runs) {
    nlohmann::json row = {{"skill", run.skill},
                          {"suite", run.suite},
                          {"verdict", VerdictLabel(run).first},
                          {"gate", run.verdict ? run.verdict->Message() : ReasonOf(run)},
                          {"gate_failed", run.failed()}};
    if (!run.result.is_null()) {
      const ScoreInterval s = ScoreIntervalOf(run.result);
      row["score"] = s.score;
      row["interval95"] = {s.low, s.high};
      row["score_metric"] = s.metric;
      row["episodes"] = run.result["episodes"].size();
      row["wall_s"] = run.result["summary"].value("wall_s", 0.0);
    }
    row["videos"] = nlohmann::json::array();
    for (const auto& v : run.videos) row["videos"].push_back(v.path);
    summary["runs"].push_back(row);
  }
  return summary;
}

std::string SummaryMarkdown(const NightlyHeader& header, const std::vector<NightlyRun>& runs) {
  std::ostringstream md;
  md << "# rsim nightly " << header.date << "\n\nrevision " << header.revision << " on "
     << header.machine << ", renderer " << header.renderer << ", wall time "
     << FormatSeconds(header.wall_s)
     << "\n\n| skill | suite | score | 95% interval | n | verdict | reason |\n"
     << "|---|---|---|---|---|---|---|\n";
  for (const NightlyRun& run : runs) {
    md << "| " << run.skill << " | " << run.suite << " | ";
    if (run.result.is_null()) {
      md << "- | - | 0";
    } else {
      const ScoreInterval s = ScoreIntervalOf(run.result);
      md << FormatScore(s.score) << " | " << FormatScore(s.low) << "–" << FormatScore(s.high)
         << " | " << run.result["episodes"].size();
    }
    md << " | " << VerdictLabel(run).first << " | " << ReasonOf(run) << " |\n";
  }
  return md.str();
}

}  // namespace

bool NightlyRun::failed() const {
  return !problem.empty() || (verdict && verdict->verdict != Verdict::kPass);
}

ScoreInterval ScoreIntervalOf(const nlohmann::json& result) {
  const nlohmann::json& summary = result["summary"];
  ScoreInterval s;
  s.score = summary.value("score", 0.0);
  if (summary.value("score_metric", "success_rate") == "avg_max_reward") {
    s.metric = "average max reward";
    s.interval = "normal 95% of the mean";
    double sum = 0, squares = 0;
    const double n = static_cast<double>(result["episodes"].size());
    for (const auto& e : result["episodes"]) {
      const double r = e.value("max_reward", 0.0);
      sum += r;
      squares += r * r;
    }
    const double mean = n > 0 ? sum / n : 0;
    const double sd = n > 1 ? std::sqrt(std::max(0.0, (squares - n * mean * mean) / (n - 1))) : 0;
    const double half = n > 0 ? 1.96 * sd / std::sqrt(n) : 0;
    s.low = std::clamp(mean - half, 0.0, 1.0);
    s.high = std::clamp(mean + half, 0.0, 1.0);
  } else {
    s.metric = "success rate";
    s.interval = "Wilson 95%";
    const nlohmann::json wilson = summary.value("success_rate_wilson95", nlohmann::json());
    if (wilson.is_array() && wilson.size() == 2) {
      s.low = wilson[0].get<double>();
      s.high = wilson[1].get<double>();
    }
  }
  return s;
}

std::string FormatSeconds(double seconds) { return Fixed(seconds, seconds < 10 ? 1 : 0) + " s"; }

std::string FormatScore(double score) { return Fixed(score, 2); }

std::string NightlyHtml(const NightlyHeader& header, const std::vector<NightlyRun>& runs,
                        const std::vector<std::pair<std::string, nlohmann::json>>& history) {
  std::ostringstream html;
  html << "<!doctype html><html lang=\"en\"><head><meta charset=\"utf-8\"><meta "
       << "name=\"viewport\" content=\"width=device-width, initial-scale=1\"><title>rsim nightly "
       << EscapeXml(header.date) << "</title><style>" << kStyle << "</style></head><body>";
  WriteHeader(header, runs, html);
  html << "<main>";
  WriteRunsTable(runs, html);
  WriteDrillDowns(runs, html);
  // Trends: the earlier nights' rows, then tonight's, per (skill, suite).
  std::map<std::string, std::vector<TrendPoint>> trends;
  auto add = [&](const std::string& night, const nlohmann::json& row) {
    if (!row.contains("score")) return;
    // Nights before the interval was per metric wrote the Wilson interval as "wilson95".
    const nlohmann::json band =
        row.value("interval95", row.value("wilson95", nlohmann::json::array({0.0, 0.0})));
    trends[row["skill"].get<std::string>() + " / " + row["suite"].get<std::string>()].push_back(
        {night, row["score"].get<double>(), band[0].get<double>(), band[1].get<double>()});
  };
  for (const auto& [night, summary] : history) {
    for (const auto& row : summary.value("runs", nlohmann::json::array())) add(night, row);
  }
  const nlohmann::json tonight = SummaryJson(header, runs);
  for (const auto& row : tonight["runs"]) add(header.date, row);
  html << "<h2>Score across nightlies</h2><p class=\"note\">Line: the score; band: its 95% "
       << "interval.</p>";
  for (const auto& [name, points] : trends) {
    html << "<section class=\"trend\"><h3>" << EscapeXml(name) << "</h3>" << TrendChart(points)
         << "</section>";
  }
  html << "</main></body></html>\n";
  return html.str();
}

void WriteNightlyPages(const fs::path& dir, const NightlyHeader& header,
                       const std::vector<NightlyRun>& runs) {
  // Earlier nights: the sibling folders with a summary.json, oldest (by name) first.
  std::vector<std::pair<std::string, nlohmann::json>> history;
  std::vector<fs::path> nights;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir.parent_path(), ec)) {
    if (e.path() != dir && fs::is_regular_file(e.path() / "summary.json")) {
      nights.push_back(e.path());
    }
  }
  std::sort(nights.begin(), nights.end());
  for (const auto& night : nights) {
    nlohmann::json summary = ReadJsonFile(night / "summary.json");
    // A night is labelled by the date it ran; nights written before "date" by their folder.
    const std::string label = summary.value("date", night.filename().string());
    history.emplace_back(label, std::move(summary));
  }
  WriteJsonAtomically(dir / "summary.json", SummaryJson(header, runs));
  WriteFileAtomically(dir / "summary.md", SummaryMarkdown(header, runs));
  WriteFileAtomically(dir / "index.html", NightlyHtml(header, runs, history));
}

}  // namespace rsim::eval
