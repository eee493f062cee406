#include "eval/plan.h"

#include <cstdlib>
#include <ctime>
#include <regex>
#include <sstream>

#include "core/error.h"
#include "core/strings.h"
#include "eval/fault_injection.h"
#include "eval/writeback.h"
#include "sim/task.h"

namespace rsim::eval {
namespace {

namespace fs = std::filesystem;

// Bad input found here: where, what, the offending value, the rule.
[[noreturn]] void Fail(std::string where, std::string what, std::string got, std::string expected) {
  ThrowInputError(std::move(where), std::move(what), std::move(expected), {}, std::move(got));
}

int EnvInt(const char* name, int fallback) {
  const char* v = std::getenv(name);
  return v != nullptr && *v != '\0' ? std::atoi(v) : fallback;
}

std::string UtcStamp() {
  const std::time_t now = std::time(nullptr);
  char stamp[32];
  std::strftime(stamp, sizeof(stamp), "%Y%m%dT%H%M%SZ", std::gmtime(&now));
  return stamp;
}

manifest::Suite LoadNamedSuite(const Workspace& ws, const std::string& id, fs::path* file) {
  *file = ws.suites_dir() / (id + ".yaml");
  if (!fs::is_regular_file(*file)) {
    const auto ids = manifest::SuiteIds(ws.suites_dir());
    ThrowUnknownChoice("--suite", "no suite '" + id + "'", id,
                       std::vector<std::string>(ids.begin(), ids.end()));
  }
  return manifest::LoadSuite(*file, ws.embodiments().names()).suite;
}

std::vector<std::unique_ptr<Session>> OpenSessions(const Workspace& ws,
                                                   const manifest::Suite& suite,
                                                   const EvalOptions& options) {
  std::vector<std::unique_ptr<Session>> sessions;
  for (const std::string& task : suite.tasks) {
    SessionOptions so;
    so.skill = options.skill;
    so.embodiment = suite.embodiment;
    so.task = task;
    so.policy = options.policy;
    so.policy_mapping = options.policy_mapping;
    so.default_width = static_cast<int>(suite.render.width);
    so.default_height = static_cast<int>(suite.render.height);
    so.shadows = suite.render.shadows;
    so.msaa_samples = static_cast<int>(suite.render.msaa_samples);
    so.renderer = options.renderer;
    if (suite.max_steps) so.max_steps = static_cast<int>(*suite.max_steps);
    sessions.push_back(Session::Open(ws, so));
  }
  return sessions;
}

// A score is a fraction (the benchmarks entry, the gates): an average max reward is one only
// when the task's reward is (PushT's coverage); ALOHA's stage rewards go up to 4.
void CheckScoreIsAFraction(const EvalPlan& plan) {
  if (plan.suite.score != "avg_max_reward") return;
  for (const auto& session : plan.sessions) {
    const double best = session->task().create(session->spec(), session->model())->max_reward();
    if (best != 1.0) {
      std::ostringstream got;
      got << "task " << session->spec().name << " rewards up to " << best;
      Fail(plan.suite_file.string(), "score: avg_max_reward needs tasks whose reward is in [0, 1]",
           got.str(), "score: success_rate, or tasks rewarding in [0, 1]");
    }
  }
}

// A reference suite runs on the reference's own scene files or not at all: each file its
// `reference.scene_sha256` pins must be one the tasks loaded, with that hash.
void CheckReferenceScenes(const EvalPlan& plan) {
  if (!plan.suite.reference) return;
  for (const auto& [file, pinned] : plan.suite.reference->scene_sha256) {
    const std::string where = plan.suite_file.string() + ": reference.scene_sha256." + file;
    if (!plan.scene_sha256.contains(file)) {
      std::vector<std::string> loaded;
      for (const auto& [name, hash] : plan.scene_sha256.items()) loaded.push_back(name);
      Fail(where, "the suite's tasks do not load this file", file,
           "one of the files they load: " + JoinChoices(loaded));
    }
    if (plan.scene_sha256[file] != pinned) {
      Fail(where, "the tasks load another version of " + plan.suite.reference->package + "'s file",
           "sha256 " + plan.scene_sha256[file].get<std::string>(),
           "sha256 " + pinned + " (" + plan.suite.reference->package + " " +
               plan.suite.reference->version + ")");
    }
  }
}

// Only a full-protocol run of the skill's own policy is recorded; say which rule a run breaks.
void CheckRecordRules(const EvalPlan& plan) {
  const Session& first = plan.first();
  const std::string total = std::to_string(plan.suite.episodes);
  std::string why;
  if (!plan.full_protocol)
    why = "a smoke run (--episodes " + std::to_string(plan.episodes) + " of " + total + ")";
  if (plan.shard.count > 1)
    why = "one shard (" + std::to_string(plan.shard.index) + "/" +
          std::to_string(plan.shard.count) + "); merge the shards, then record";
  if (!first.policy_is_skills_own())
    why = "a --policy override (" + std::string(first.policy().name) + ")";
  if (!why.empty()) {
    Fail("--record", "only a full-protocol run of the skill's own policy is recorded", why,
         "all " + total + " episodes of " + plan.suite.id + ", no --policy, no --shard");
  }
  // A destination that leads out of the skill folder is refused now, not after the run.
  CheckRecordable(first.skill()->file, plan.suite.id);
}

fs::path OutputFolder(const Workspace& ws, const EvalPlan& plan, const EvalOptions& options) {
  if (options.resume && options.out.empty()) {
    Fail("--resume", "a resume needs the interrupted run's folder", "no folder",
         "--resume OUT_DIR, or --out OUT_DIR --resume");
  }
  if (!options.out.empty()) return options.out;
  const Session& first = plan.first();
  const std::string skill_dir =
      first.skill() ? first.skill()->file.parent_path().filename().string() : first.embodiment();
  return ws.root / "results" / "runs" / (plan.suite.id + "__" + skill_dir + "__" + UtcStamp());
}

}  // namespace

Shard ResolveShard(const std::string& flag) {
  Shard shard;
  if (!flag.empty()) {
    static const std::regex kShard(R"(^(\d+)/(\d+)$)");
    std::smatch m;
    if (!std::regex_match(flag, m, kShard))
      Fail("--shard", "malformed shard", flag, "K/N, e.g. 0/3");
    shard = {std::stoi(m[1]), std::stoi(m[2])};
  } else if (std::getenv("SLURM_ARRAY_TASK_ID") != nullptr) {
    shard = {EnvInt("SLURM_ARRAY_TASK_ID", 0) - EnvInt("SLURM_ARRAY_TASK_MIN", 0),
             EnvInt("SLURM_ARRAY_TASK_COUNT", 1)};
  } else if (std::getenv("JOB_COMPLETION_INDEX") != nullptr) {
    shard = {EnvInt("JOB_COMPLETION_INDEX", 0), EnvInt("RSIM_SHARD_COUNT", 1)};
  }
  if (shard.count < 1 || shard.index < 0 || shard.index >= shard.count) {
    Fail("--shard", "shard index out of range",
         std::to_string(shard.index) + "/" + std::to_string(shard.count), "0 <= K < N");
  }
  return shard;
}

std::vector<EpisodeItem> ShardItems(std::size_t task_count, int episodes, Shard shard) {
  std::vector<EpisodeItem> items;
  for (std::size_t t = 0; t < task_count; ++t) {
    for (int i = 0; i < episodes; ++i) {
      if (i % shard.count == shard.index) items.push_back({t, i});
    }
  }
  return items;
}

JournalMatch MatchJournal(const std::vector<std::string>& tasks,
                          const std::vector<EpisodeItem>& items,
                          std::vector<EpisodeRecord> journaled, const fs::path& journal_file) {
  JournalMatch match;
  match.records.resize(items.size());
  for (EpisodeRecord& rec : journaled) {
    std::size_t k = 0;
    while (k < items.size() && (tasks[items[k].task] != rec.task || items[k].index != rec.index))
      ++k;
    if (k == items.size() || match.records[k].has_value()) {
      Fail(journal_file.string(), "a journaled episode is not one of this run's",
           rec.task + " #" + std::to_string(rec.index), "each episode of this shard once");
    }
    match.records[k] = std::move(rec);
  }
  for (std::size_t k = 0; k < items.size(); ++k) {
    if (!match.records[k].has_value()) match.pending.push_back(k);
  }
  return match;
}

nlohmann::json EvalPlan::skill_name() const {
  return first().skill() ? nlohmann::json(first().skill()->manifest.name) : nlohmann::json();
}

std::string EvalPlan::policy_name() const {
  const std::string name = first().policy().name;
  for (const auto& s : sessions) {
    if (s->policy().name != name) return "scripted";  // only experts differ by task
  }
  return name;
}

EvalPlan PlanEvaluation(const Workspace& ws, const EvalOptions& options) {
  EvalPlan plan;
  plan.suite = LoadNamedSuite(ws, options.suite, &plan.suite_file);
  plan.shard = ResolveShard(options.shard);
  if (plan.shard.count > 1 && plan.shard.index == FailingShard()) {
    throw Error("rsim eval: shard " + std::to_string(plan.shard.index) + "/" +
                std::to_string(plan.shard.count) +
                " fails: fault injected (RSIM_FAULT_FAIL_SHARD)");
  }
  plan.episodes = options.episodes.value_or(static_cast<int>(plan.suite.episodes));
  if (plan.episodes < 1)
    Fail("--episodes", "at least one episode", std::to_string(plan.episodes), ">= 1");
  if (options.jobs < 1) Fail("--jobs", "at least one worker", std::to_string(options.jobs), ">= 1");
  if (options.skill.empty() && options.policy.empty()) {
    Fail("--skill", "a run needs a skill or a policy", "neither --skill nor --policy",
         "--skill NAME, or --policy scripted (each task's expert) or another registered policy");
  }
  if (options.skill.empty() && options.record) {
    Fail("--record", "a record belongs to a skill", "no --skill",
         "--skill NAME (the record goes to rskills/NAME/eval/" + plan.suite.id + ".json)");
  }
  plan.full_protocol = plan.episodes == static_cast<int>(plan.suite.episodes);

  plan.sessions = OpenSessions(ws, plan.suite, options);
  plan.scene_sha256 = nlohmann::json::object();
  for (const auto& s : plan.sessions) plan.scene_sha256.update(s->SceneFileHashes());
  CheckReferenceScenes(plan);
  CheckScoreIsAFraction(plan);
  if (options.record) CheckRecordRules(plan);
  plan.out_dir = OutputFolder(ws, plan, options);
  plan.items = ShardItems(plan.suite.tasks.size(), plan.episodes, plan.shard);

  const Session& first = plan.first();
  plan.suite_sha256 = Sha256File(plan.suite_file);
  plan.policy_weights_sha256 = first.policy_weights_sha256();
  plan.render = {{"width", first.render().width},
                 {"height", first.render().height},
                 {"shadows", plan.suite.render.shadows},
                 {"msaa_samples", plan.suite.render.msaa_samples}};
  plan.latency = LatencyToJson(first.rollout().latency);
  plan.identity = {{"journal", 1},
                   {"suite", plan.suite.id},
                   {"skill", plan.skill_name()},
                   {"policy", plan.policy_name()},
                   {"tasks", plan.suite.tasks},
                   {"episodes_per_task", plan.episodes},
                   {"base_seed", plan.suite.base_seed},
                   {"max_steps", first.rollout().max_steps},
                   {"shard", {{"index", plan.shard.index}, {"count", plan.shard.count}}},
                   {"render", plan.render},
                   {"latency", plan.latency},
                   {"scene_sha256", plan.scene_sha256},
                   {"suite_sha256", plan.suite_sha256},
                   {"policy_weights_sha256", plan.policy_weights_sha256}};
  return plan;
}

}  // namespace rsim::eval
