#include "eval/nightly_command.h"

#include <algorithm>
#include <chrono>
#include <ctime>
#include <fstream>
#include <sstream>

#include "core/error.h"
#include "eval/build_info.h"
#include "eval/cli.h"
#include "eval/command.h"
#include "eval/eval_command.h"
#include "eval/gate.h"
#include "eval/nightly_page.h"
#include "eval/results.h"
#include "eval/run_command.h"
#include "eval/session.h"
#include "eval/submit_command.h"
#include "eval/writeback.h"
#include "manifest/manifest.h"
#include "manifest/suite.h"

namespace rsim::eval {
namespace {

namespace fs = std::filesystem;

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

// One finished suite run, judged against the skill's record as rsim gate --dynamic judges it.
NightlyRun RunOf(const std::string& skill, const std::string& suite, nlohmann::json result,
                 const fs::path& manifest, bool same_policy) {
  NightlyRun run{.skill = skill, .suite = suite, .result = std::move(result)};
  if (const std::optional<nlohmann::json> record = ReadRecord(manifest, suite)) {
    run.verdict = JudgeAgainstRecord(*record, run.result, skill, same_policy);
  }
  return run;
}

// Films up to kVideosPerSuite episodes beside the suite's results, failed ones first (the first
// episode when none failed); a video that cannot be made is left out.
constexpr std::size_t kVideosPerSuite = 2;

void FilmEpisodes(const Workspace& ws, const NightlyOptions& options, const fs::path& manifest,
                  const manifest::Suite& suite, NightlyRun& run) {
  std::vector<const nlohmann::json*> chosen;
  for (const auto& e : run.result["episodes"]) {
    if (!e.value("success", false) && chosen.size() < kVideosPerSuite) chosen.push_back(&e);
  }
  if (chosen.empty() && !run.result["episodes"].empty()) {
    chosen.push_back(&run.result["episodes"][0]);
  }
  for (const nlohmann::json* e : chosen) {
    const std::string task = e->value("task", suite.tasks.front());
    const int index = e->value("index", 0);
    const std::string name = suite.id + "__" + task + "_" + std::to_string(index) + ".mp4";
    RunOptions film;
    film.skill = manifest.string();
    film.task = task;
    film.seed = static_cast<std::uint64_t>(suite.base_seed + index);
    film.video = (fs::path(options.out) / run.skill / name).string();
    film.renderer = options.renderer;
    film.policy = options.policy;
    film.policy_mapping = options.policy_mapping;
    std::ostringstream video_out, video_err;
    if (RunCommand(ws, film, video_out, video_err) != kExitOk) continue;
    run.videos.push_back(
        {index, task, (fs::path(run.skill) / name).string(), !e->value("success", false)});
  }
}

// Tonight's header: the UTC date it started, the build, the machine, the first run's renderer.
NightlyHeader HeaderOf(const std::vector<NightlyRun>& runs, const NightlyOptions& options,
                       std::time_t started, double wall_s) {
  char date[16];
  std::strftime(date, sizeof(date), "%Y-%m-%d", std::gmtime(&started));
  const nlohmann::json machine = BaseProvenance("")["machine"];
  NightlyHeader header{.date = date,
                       .revision = std::string(BuildRevision()),
                       .machine = machine.value("cpu", "?") + ", " +
                                  std::to_string(machine.value("hardware_threads", 0)) +
                                  " hardware threads, " + machine.value("hostname", "?"),
                       .renderer = "no camera rendered (--renderer " + options.renderer + ")",
                       .wall_s = wall_s,
                       .command_line = options.command_line};
  for (const NightlyRun& run : runs) {
    if (run.result.is_null()) continue;
    header.renderer = run.result["provenance"].value("gl_renderer", header.renderer);
    break;
  }
  return header;
}

std::string ReadText(const fs::path& file) {
  std::ifstream in(file);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

// Tonight's (skill, suite) pairs: each --skill (every skill when none) with its suites.
using NightlyPlan = std::vector<std::pair<fs::path, std::vector<manifest::Suite>>>;

NightlyPlan PlanNightly(const Workspace& ws, const NightlyOptions& options) {
  if (!options.policy.empty() && options.skills.empty()) {
    ThrowInputError("--policy", "one policy in place of every skill's own",
                    "--policy with the skills it stands in for: --skill NAME (repeatable)", {},
                    options.policy);
  }
  if (options.dry_run && !options.slurm) {
    ThrowInputError("--dry-run", "nothing to print without --slurm", "--slurm --dry-run");
  }
  if (options.slurm && options.from_merged) {
    ThrowInputError("--slurm", "two sources of tonight's results",
                    "--slurm (submit) or --from-merged (the report job), not both");
  }
  const auto suites = manifest::LoadSuites(ws.suites_dir(), ws.embodiments().names());
  const manifest::ManifestContext context = ws.ManifestContext();
  std::vector<fs::path> files;
  for (const std::string& skill : options.skills) files.push_back(ws.ResolveSkill(skill));
  if (options.skills.empty()) files = ws.SkillManifests();
  NightlyPlan plan;
  for (const auto& file : files) {
    plan.emplace_back(file, SuitesOf(manifest::LoadManifest(file, context).manifest, suites));
  }
  return plan;
}

// What a suite that could not be submitted left for the report job: its reason.
constexpr const char* kSubmitProblemFile = "could_not_submit.txt";

// --slurm: one array and merge job per (skill, suite) into OUT/<skill>/<suite>/, then the report
// job after every merge job (afterany), which runs `rsim nightly --from-merged`.
int SubmitNightly(const Workspace& ws, const NightlyOptions& options, const NightlyPlan& plan,
                  std::ostream& out, std::ostream& err) {
  const fs::path dir = fs::absolute(options.out).lexically_normal();
  if (fs::exists(dir / "slurm" / "jobs.json") && !options.dry_run) {
    ThrowInputError("--out", "the folder holds an earlier Slurm nightly", "a new folder", {},
                    dir.string());
  }
  // Bad flags are refused before anything is submitted; past here a suite that cannot be
  // submitted (a bad manifest, a scene that does not fit) is tonight's entry, not the end of it.
  if (options.shards < 1) {
    ThrowInputError("--shards", "too few shards", "1 or more", {}, std::to_string(options.shards));
  }
  if (options.jobs < 1) {
    ThrowInputError("--jobs", "too few workers", "1 or more", {}, std::to_string(options.jobs));
  }
  std::vector<std::string> merge_jobs;
  nlohmann::json submitted = nlohmann::json::array();
  fs::path rsim, root;
  for (const auto& [file, skill_suites] : plan) {
    const std::string skill = file.parent_path().filename().string();
    for (const manifest::Suite& suite : skill_suites) {
      SubmitOptions submit;
      submit.scheduler = "slurm";
      submit.skill = file.string();
      submit.suite = suite.id;
      submit.shards = static_cast<int>(std::min<std::int64_t>(options.shards, suite.episodes));
      submit.jobs = options.jobs;
      submit.policy = options.policy;
      submit.policy_mapping = options.policy_mapping;
      submit.renderer = options.renderer;
      submit.partition = options.partition;
      submit.time_limit = options.time_limit;
      submit.out = (dir / skill / suite.id).string();
      submit.dry_run = options.dry_run;
      submit.command_line = options.command_line;
      err << "nightly --slurm: " << skill << " / " << suite.id << '\n';
      try {
        const ShardedRun run = PlanSubmission(ws, submit);
        rsim = run.rsim;
        root = run.root;
        const SubmittedJobs jobs = SubmitSlurm(run, submit, out);
        if (!jobs.merge_job.empty()) merge_jobs.push_back(jobs.merge_job);
        submitted.push_back({{"skill", skill},
                             {"suite", suite.id},
                             {"array_job", jobs.array_job},
                             {"merge_job", jobs.merge_job}});
      } catch (const PolicyUnavailable& e) {
        err << "  skipped: " << e.what() << '\n';
        break;  // not runnable here: no suite of this skill is
      } catch (const Error& e) {
        // This suite's entry on tonight's page, as a local nightly shows it.
        err << "  could not submit: " << e.what() << '\n';
        if (!options.dry_run) {
          fs::create_directories(dir / skill / suite.id);
          WriteFileAtomically(
              dir / skill / suite.id / kSubmitProblemFile,
              std::string(dynamic_cast<const MismatchError*>(&e) ? "does not fit: "
                                                                 : "could not run: ") +
                  e.what());
        }
      }
    }
  }
  if (rsim.empty()) {
    err << "rsim nightly --slurm: no runnable skill found\n";
    return kExitGateFailed;
  }
  std::vector<std::string> flags = {"--jobs", std::to_string(options.jobs)};
  for (const std::string& skill : options.skills) flags.insert(flags.end(), {"--skill", skill});
  if (!options.policy.empty()) flags.insert(flags.end(), {"--policy", options.policy});
  if (!options.policy_mapping.empty())
    flags.insert(flags.end(), {"--policy-mapping", options.policy_mapping});
  if (!options.videos) flags.push_back("--no-videos");
  if (options.renderer != "auto") flags.insert(flags.end(), {"--renderer", options.renderer});
  const std::string script =
      SlurmNightlyReportScript(rsim, root, dir, options.partition, options.jobs, flags);
  const fs::path script_file = dir / "slurm" / "report.sbatch";
  if (options.dry_run) {
    out << "# " << script_file.string() << "\n"
        << script << "\n# submitted as:\n"
        << "#   sbatch --parsable --dependency=afterany:<every merge job> " << script_file.string()
        << "\n";
    return kExitOk;
  }
  fs::create_directories(script_file.parent_path());
  WriteFileAtomically(script_file, script);
  std::vector<std::string> sbatch = {"sbatch", "--parsable"};
  std::string after;
  for (const std::string& job : merge_jobs) after += (after.empty() ? "" : ":") + job;
  if (!after.empty()) sbatch.push_back("--dependency=afterany:" + after);
  sbatch.push_back(script_file.string());
  const std::string report_job = SubmitBatchScript(sbatch);
  WriteJsonAtomically(dir / "slurm" / "jobs.json",
                      {{"scheduler", "slurm"},
                       {"suites", submitted},
                       {"report_job", report_job},
                       {"submitted_unix", static_cast<std::int64_t>(std::time(nullptr))},
                       {"command", options.command_line}});
  out << "nightly --slurm: " << submitted.size() << " suite runs submitted; report job "
      << report_job << " writes " << (dir / "index.html").string() << " after them\n";
  return kExitOk;
}

}  // namespace

int NightlyCommand(const Workspace& ws, const NightlyOptions& options, std::ostream& out,
                   std::ostream& err) {
  const fs::path dir = options.out;
  std::vector<NightlyRun> runs;
  std::time_t started_at = std::time(nullptr);
  auto start = std::chrono::steady_clock::now();
  // Every (skill, suite) pair first, so that progress can say "3/12".
  const NightlyPlan plan = PlanNightly(ws, options);
  std::size_t total = 0;
  for (const auto& [file, skill_suites] : plan) total += skill_suites.size();
  if (options.slurm) return SubmitNightly(ws, options, plan, out, err);
  fs::create_directories(dir);
  if (options.from_merged) {
    // Tonight started when the Slurm nightly was submitted.
    const nlohmann::json jobs = ReadJsonFile(dir / "slurm" / "jobs.json");
    started_at = static_cast<std::time_t>(jobs.at("submitted_unix").get<std::int64_t>());
    start -= std::chrono::seconds(std::time(nullptr) - started_at);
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
      eval.policy = options.policy;
      eval.policy_mapping = options.policy_mapping;
      eval.progress_label = "  " + skill + " / " + suite.id;
      eval.command_line = options.command_line;
      nlohmann::json result;
      std::ostringstream quiet;  // the summary line below says it shorter
      if (options.from_merged) {
        // The report job of a Slurm nightly: this suite's merged shards, or why there are none.
        const fs::path folder = dir / skill / suite.id;
        if (!fs::exists(folder)) {
          err << "  skipped: not submitted\n";
          continue;
        }
        if (fs::exists(folder / kSubmitProblemFile)) {
          runs.push_back({.skill = skill,
                          .suite = suite.id,
                          .problem = ReadText(folder / kSubmitProblemFile)});
          continue;
        }
        if (!fs::exists(folder / "merged.json")) {
          runs.push_back({.skill = skill,
                          .suite = suite.id,
                          .problem = "could not run: its shards did not merge (" +
                                     (folder / "merge.out").string() + ")"});
          continue;
        }
        result = ReadJsonFile(folder / "merged.json");
      } else {
        try {
          result = RunEvaluation(ws, eval, quiet, err);
        } catch (const PolicyUnavailable& e) {
          err << "  skipped: " << e.what() << '\n';
          started += skill_suites.size() - (&suite - skill_suites.data()) - 1;
          break;  // not runnable here: no suite of this skill is
        } catch (const MismatchError& e) {
          runs.push_back({.skill = skill,
                          .suite = suite.id,
                          .problem = std::string("does not fit: ") + e.what()});
          continue;
        } catch (const Error& e) {
          // A server that is down, a bad file: tonight's entry for this suite, not the end of
          // the night.
          err << "  could not run: " << e.what() << '\n';
          runs.push_back({.skill = skill,
                          .suite = suite.id,
                          .problem = std::string("could not run: ") + e.what()});
          continue;
        }
      }
      NightlyRun run = RunOf(skill, suite.id, std::move(result), file, options.policy.empty());
      if (options.videos) FilmEpisodes(ws, options, file, suite, run);
      out << (run.failed() ? "FAIL " : "ok   ") << skill << " / " << suite.id << ": score "
          << FormatScore(run.result["summary"]["score"].get<double>()) << " over "
          << run.result["episodes"].size() << " episodes ("
          << (run.verdict ? run.verdict->Message() : "no baseline") << ")\n";
      runs.push_back(std::move(run));
    }
  }
  const double wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  WriteNightlyPages(dir, HeaderOf(runs, options, started_at, wall_s), runs);
  const bool failed =
      std::any_of(runs.begin(), runs.end(), [](const NightlyRun& r) { return r.failed(); });
  out << "nightly: " << runs.size() << " suite runs in " << FormatSeconds(wall_s) << " -> "
      << (dir / "index.html").string() << '\n';
  if (runs.empty()) err << "rsim nightly: no runnable skill found\n";
  return failed ? kExitGateFailed : kExitOk;
}

void AddNightlyFlags(CLI::App& c, NightlyOptions& o) {
  c.add_option("--out", o.out, "Output folder, e.g. results/nightly/2026-12-12")->required();
  c.add_option("--jobs", o.jobs, "Worker threads")->capture_default_str();
  c.add_flag(
      "--no-videos", [&o](std::int64_t) { o.videos = false; },
      "Skip filming episodes (failed ones first, else the first) of each suite");
  c.add_option("--skill", o.skills, "Only this skill (repeatable; default: every skill)");
  c.add_option("--policy", o.policy,
               "A candidate in place of each --skill's own policy: a registered one, or "
               "ws://HOST:PORT for a policy served over openpi's WebSocket protocol");
  AddPolicyMappingOption(c, o.policy_mapping);
  c.add_flag("--slurm", o.slurm,
             "Submit tonight to Slurm: a job array and merge job per suite, then a report job "
             "(run where sbatch is)");
  c.add_option("--shards", o.shards, "--slurm: array tasks per suite")->capture_default_str();
  c.add_option("--partition", o.partition, "--slurm: the partition (default: the cluster's)");
  c.add_option("--time", o.time_limit, "--slurm: each shard's time limit, e.g. 30:00");
  c.add_flag("--dry-run", o.dry_run, "--slurm: print the batch scripts and submit nothing");
  c.add_flag("--from-merged", o.from_merged,
             "Page tonight from OUT/<skill>/<suite>/merged.json (what --slurm's report job runs)");
}

}  // namespace rsim::eval
