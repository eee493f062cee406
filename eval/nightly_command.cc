#include "eval/nightly_command.h"

#include <algorithm>
#include <chrono>
#include <fstream>
#include <iomanip>
#include <map>
#include <sstream>

#include "eval/cli.h"
#include "eval/command.h"
#include "eval/eval_command.h"
#include "eval/gate.h"
#include "eval/results.h"
#include "eval/run_command.h"
#include "eval/session.h"
#include "eval/writeback.h"
#include "manifest/manifest.h"
#include "manifest/suite.h"

namespace rsim::eval {
namespace {

namespace fs = std::filesystem;

struct Row {
  std::string skill, suite;
  double score = 0, low = 0, high = 0, wall_s = 0;
  int episodes = 0;
  std::string gate = "no baseline";
  bool gate_failed = false;
  std::string video;
};

// The suites a skill is evaluated on: its embodiment's suites whose tasks it declares (all of
// them when it declares none).
std::vector<manifest::Suite> SuitesOf(const manifest::Manifest& m,
                                      const std::vector<manifest::LoadedSuite>& suites) {
  std::vector<manifest::Suite> out;
  for (const auto& s : suites) {
    if (std::find(m.embodiment_tags.begin(), m.embodiment_tags.end(), s.suite.embodiment) ==
        m.embodiment_tags.end()) {
      continue;
    }
    const bool declared =
        std::all_of(s.suite.tasks.begin(), s.suite.tasks.end(), [&](const auto& t) {
          return m.evaluated_tasks.empty() ||
                 std::find(m.evaluated_tasks.begin(), m.evaluated_tasks.end(), t) !=
                     m.evaluated_tasks.end();
        });
    if (declared) out.push_back(s.suite);
  }
  return out;
}

// An SVG line chart of one skill's success rate across nightlies.
std::string Chart(const std::vector<std::pair<std::string, double>>& points) {
  const int w = 480, h = 160, pad = 30;
  std::ostringstream svg;
  svg << "<svg width=\"" << w << "\" height=\"" << h << "\" xmlns=\"http://www.w3.org/2000/svg\">"
      << "<rect width=\"100%\" height=\"100%\" fill=\"#fafafa\" stroke=\"#ccc\"/>"
      << "<text x=\"4\" y=\"" << pad << "\" font-size=\"10\">1.0</text><text x=\"4\" y=\""
      << h - pad
      << "\" font-size=\"10\">0.0</text><polyline fill=\"none\" stroke=\"#1f77b4\" "
         "stroke-width=\"2\" points=\"";
  for (std::size_t i = 0; i < points.size(); ++i) {
    const double x = pad + (points.size() == 1 ? 0.0 : (w - 2.0 * pad) * i / (points.size() - 1));
    const double y = h - pad - (h - 2.0 * pad) * points[i].second;
    svg << x << "," << y << " ";
  }
  svg << "\"/>";
  for (std::size_t i = 0; i < points.size(); ++i) {
    const double x = pad + (points.size() == 1 ? 0.0 : (w - 2.0 * pad) * i / (points.size() - 1));
    const double y = h - pad - (h - 2.0 * pad) * points[i].second;
    svg << "<circle cx=\"" << x << "\" cy=\"" << y << "\" r=\"3\" fill=\"#1f77b4\"><title>"
        << points[i].first << ": " << points[i].second << "</title></circle>";
  }
  svg << "</svg>";
  return svg.str();
}

// One finished suite run: its score and interval, and the gate against the skill's record.
Row RowOf(const std::string& skill, const std::string& suite, const nlohmann::json& result,
          const fs::path& manifest) {
  Row row{skill, suite};
  row.score = result["summary"]["score"].get<double>();
  row.low = result["summary"]["success_rate_wilson95"][0].get<double>();
  row.high = result["summary"]["success_rate_wilson95"][1].get<double>();
  row.wall_s = result["summary"]["wall_s"].get<double>();
  row.episodes = result["summary"]["episodes"].get<int>();
  if (const std::optional<nlohmann::json> record = ReadRecord(manifest, suite)) {
    // The verdict rsim gate --dynamic gives on the same two runs (eval/gate.h).
    const SuiteVerdict v = JudgeAgainstRecord(*record, result, skill, /*same_policy=*/true);
    row.gate_failed = v.verdict != Verdict::kPass;
    row.gate = v.Message();
  }
  return row;
}

// Films the suite's first episode beside its results; returns the video's path below the
// nightly folder, or "" when it could not be made.
std::string FilmFirstEpisode(const Workspace& ws, const NightlyOptions& options,
                             const fs::path& manifest, const manifest::Suite& suite) {
  const std::string skill = manifest.parent_path().filename().string();
  RunOptions run;
  run.skill = manifest.string();
  run.task = suite.tasks.front();
  run.seed = static_cast<std::uint64_t>(suite.base_seed);
  run.video = (fs::path(options.out) / skill / (suite.id + ".mp4")).string();
  run.renderer = options.renderer;
  std::ostringstream video_out, video_err;
  if (RunCommand(ws, run, video_out, video_err) != kExitOk) return "";
  return (fs::path(skill) / (suite.id + ".mp4")).string();
}

// summary.json, summary.md and index.html (with a chart per skill and suite across the earlier
// nightlies beside `dir`).
void WritePages(const fs::path& dir, const std::vector<Row>& rows, double wall_s,
                const std::string& command_line) {
  // summary.json
  nlohmann::json summary = {{"provenance", BaseProvenance(command_line)}, {"wall_s", wall_s}};
  summary["runs"] = nlohmann::json::array();
  for (const Row& r : rows) {
    summary["runs"].push_back({{"skill", r.skill},
                               {"suite", r.suite},
                               {"score", r.score},
                               {"wilson95", {r.low, r.high}},
                               {"episodes", r.episodes},
                               {"wall_s", r.wall_s},
                               {"gate", r.gate},
                               {"gate_failed", r.gate_failed},
                               {"video", r.video}});
  }
  WriteJsonAtomically(dir / "summary.json", summary);

  // History: earlier nightlies are the sibling folders with a summary.json.
  std::map<std::string, std::vector<std::pair<std::string, double>>> history;
  std::vector<fs::path> nights;
  for (const auto& e : fs::directory_iterator(dir.parent_path())) {
    if (fs::is_regular_file(e.path() / "summary.json")) nights.push_back(e.path());
  }
  std::sort(nights.begin(), nights.end());
  for (const auto& night : nights) {
    const nlohmann::json s = ReadJsonFile(night / "summary.json");
    for (const auto& r : s["runs"]) {
      history[r["skill"].get<std::string>() + " / " + r["suite"].get<std::string>()].push_back(
          {night.filename().string(), r["score"].get<double>()});
    }
  }

  std::ostringstream md, html;
  md << "# rsim nightly " << dir.filename().string()
     << "\n\n| skill | suite | score | 95% Wilson | episodes | gate |\n|---|---|---|---|---|---|\n";
  html << "<!doctype html><html><head><meta charset=\"utf-8\"><title>rsim nightly "
       << dir.filename().string() << "</title></head><body><h1>rsim nightly "
       << dir.filename().string() << "</h1><p>wall time " << std::fixed << std::setprecision(1)
       << wall_s << " s</p><table border=\"1\" cellpadding=\"4\"><tr><th>skill</th><th>suite</th>"
       << "<th>score</th><th>95% Wilson</th><th>gate</th><th>video</th></tr>";
  for (const Row& r : rows) {
    md << "| " << r.skill << " | " << r.suite << " | " << std::setprecision(3) << r.score << " | "
       << r.low << "–" << r.high << " | " << r.episodes << " | " << r.gate << " |\n";
    html << "<tr><td>" << r.skill << "</td><td>" << r.suite << "</td><td>" << r.score << "</td><td>"
         << r.low << "–" << r.high << "</td><td>" << r.gate << "</td><td>"
         << (r.video.empty() ? ""
                             : "<video src=\"" + r.video + "\" width=\"240\" controls></video>")
         << "</td></tr>";
  }
  html << "</table><h2>Success rate across nightlies</h2>";
  for (const auto& [name, points] : history) html << "<h3>" << name << "</h3>" << Chart(points);
  html << "</body></html>\n";
  md << "\nwall time " << std::setprecision(1) << wall_s << " s\n";
  std::ofstream(dir / "summary.md") << md.str();
  std::ofstream(dir / "index.html") << html.str();
}

}  // namespace

int NightlyCommand(const Workspace& ws, const NightlyOptions& options, std::ostream& out,
                   std::ostream& err) {
  const fs::path dir = options.out;
  fs::create_directories(dir);
  const auto suites = manifest::LoadSuites(ws.suites_dir(), ws.embodiments().names());
  const manifest::ManifestContext context = ws.ManifestContext();
  std::vector<Row> rows;
  const auto start = std::chrono::steady_clock::now();
  // Every (skill, suite) pair first, so that progress can say "3/12".
  std::vector<std::pair<fs::path, std::vector<manifest::Suite>>> plan;
  std::size_t total = 0;
  for (const auto& file : ws.SkillManifests()) {
    plan.emplace_back(file, SuitesOf(manifest::LoadManifest(file, context).manifest, suites));
    total += plan.back().second.size();
  }
  std::size_t started = 0;
  for (const auto& [file, skill_suites] : plan) {
    const std::string skill = file.parent_path().filename().string();
    for (const manifest::Suite& suite : skill_suites) {
      ++started;
      err << "nightly [" << started << "/" << total << "] " << skill << " / " << suite.id << '\n';
      EvalOptions eval;
      eval.skill = file.string();
      eval.suite = suite.id;
      eval.jobs = options.jobs;
      eval.out = (dir / skill / suite.id).string();
      eval.renderer = options.renderer;
      eval.progress_label = "  " + skill + " / " + suite.id;
      eval.command_line = options.command_line;
      nlohmann::json result;
      std::ostringstream quiet;  // the summary line below says it shorter
      try {
        result = RunEvaluation(ws, eval, quiet, err);
      } catch (const PolicyUnavailable& e) {
        err << "  skipped: " << e.what() << '\n';
        started += skill_suites.size() - (&suite - skill_suites.data()) - 1;
        break;  // not runnable here: no suite of this skill is
      } catch (const MismatchError& e) {
        rows.push_back(
            {skill, suite.id, 0, 0, 0, 0, 0, std::string("does not fit: ") + e.what(), true, ""});
        continue;
      }
      Row row = RowOf(skill, suite.id, result, file);
      if (options.videos) row.video = FilmFirstEpisode(ws, options, file, suite);
      out << (row.gate_failed ? "FAIL " : "ok   ") << skill << " / " << suite.id << ": score "
          << row.score << " over " << row.episodes << " episodes (" << row.gate << ")\n";
      rows.push_back(row);
    }
  }
  const double wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  WritePages(dir, rows, wall_s, options.command_line);
  const bool failed =
      std::any_of(rows.begin(), rows.end(), [](const Row& r) { return r.gate_failed; });
  out << "nightly: " << rows.size() << " suite runs in " << std::setprecision(1) << wall_s
      << " s -> " << (dir / "index.html").string() << '\n';
  if (rows.empty()) err << "rsim nightly: no runnable skill found\n";
  return failed ? kExitGateFailed : kExitOk;
}

void AddNightlyFlags(CLI::App& c, NightlyOptions& o) {
  c.add_option("--out", o.out, "Output folder, e.g. results/nightly/2026-12-12")->required();
  c.add_option("--jobs", o.jobs, "Worker threads")->capture_default_str();
  c.add_flag(
      "--no-videos", [&o](std::int64_t) { o.videos = false; },
      "Skip filming the first episode of each suite");
}

}  // namespace rsim::eval
