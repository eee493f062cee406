#include "eval/eval_command.h"

#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstdlib>
#include <ctime>
#include <iomanip>
#include <map>
#include <mutex>
#include <regex>
#include <sstream>
#include <thread>

#include "core/confined_folder.h"
#include "core/strings.h"
#include "eval/cli.h"
#include "eval/command.h"
#include "eval/interrupt.h"
#include "eval/journal.h"
#include "eval/results.h"
#include "eval/session.h"
#include "eval/watchdog.h"
#include "eval/writeback.h"
#include "manifest/manifest.h"
#include "manifest/suite.h"
#include "sim/task.h"

namespace rsim::eval {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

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

// Progress on stderr: a bar with ETA on a terminal, a plain line per episode otherwise.
class Progress {
 public:
  Progress(std::ostream& err, int total, bool bar)
      : err_(err), total_(total), bar_(bar && isatty(STDERR_FILENO)), start_(Clock::now()) {}
  void Done(const EpisodeRecord& rec) {
    std::lock_guard<std::mutex> lock(mutex_);
    ++done_;
    successes_ += rec.result.success;
    const double elapsed = std::chrono::duration<double>(Clock::now() - start_).count();
    const double eta = done_ > 0 ? elapsed / done_ * (total_ - done_) : 0;
    if (bar_) {
      const int width = 30;
      const int filled = total_ > 0 ? width * done_ / total_ : width;
      err_ << "\r[" << std::string(filled, '#') << std::string(width - filled, '.') << "] " << done_
           << "/" << total_ << " episodes, " << successes_ << " successes, ETA " << std::fixed
           << std::setprecision(0) << eta << " s   " << std::defaultfloat << std::flush;
      if (done_ == total_) err_ << '\n';
    } else {
      err_ << "episode " << done_ << "/" << total_ << ": " << rec.task << " #" << rec.index
           << " seed " << rec.result.seed << " " << (rec.result.success ? "success" : "failure")
           << " (" << OutcomeName(rec.result.outcome) << "), ETA " << std::fixed
           << std::setprecision(0) << eta << " s" << std::defaultfloat << '\n';
    }
  }

 private:
  std::ostream& err_;
  const int total_;
  const bool bar_;
  const Clock::time_point start_;
  std::mutex mutex_;
  int done_ = 0;
  int successes_ = 0;
};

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

nlohmann::json RunEvaluation(const Workspace& ws, const EvalOptions& options, std::ostream& out,
                             std::ostream& err) {
  const fs::path suite_file = ws.suites_dir() / (options.suite + ".yaml");
  if (!fs::is_regular_file(suite_file)) {
    const auto ids = manifest::SuiteIds(ws.suites_dir());
    std::vector<std::string> names(ids.begin(), ids.end());
    ThrowUnknownChoice("--suite", "no suite '" + options.suite + "'", options.suite, names);
  }
  const manifest::Suite suite = manifest::LoadSuite(suite_file, ws.embodiments().names()).suite;
  const Shard shard = ResolveShard(options.shard);
  const int episodes = options.episodes.value_or(static_cast<int>(suite.episodes));
  if (episodes < 1) Fail("--episodes", "at least one episode", std::to_string(episodes), ">= 1");
  if (options.jobs < 1) Fail("--jobs", "at least one worker", std::to_string(options.jobs), ">= 1");

  // Sessions: one per task, shared by the workers (one const mjModel each).
  std::vector<std::unique_ptr<Session>> sessions;
  for (const std::string& task : suite.tasks) {
    SessionOptions so;
    so.skill = options.skill;
    so.embodiment = suite.embodiment;
    so.task = task;
    so.policy = options.policy;
    so.default_width = static_cast<int>(suite.render.width);
    so.default_height = static_cast<int>(suite.render.height);
    so.shadows = suite.render.shadows;
    so.msaa_samples = static_cast<int>(suite.render.msaa_samples);
    so.renderer = options.renderer;
    if (suite.max_steps) so.max_steps = static_cast<int>(*suite.max_steps);
    sessions.push_back(Session::Open(ws, so));
  }
  // A score is a fraction (the benchmarks entry, the gates): an average max reward is one only
  // when the task's reward is (PushT's coverage); ALOHA's stage rewards go up to 4.
  if (suite.score == "avg_max_reward") {
    for (const auto& session : sessions) {
      const std::string& task = session->spec().name;
      const double best = session->task().create(session->spec(), session->model())->max_reward();
      if (best != 1.0) {
        std::ostringstream got;
        got << "task " << task << " rewards up to " << best;
        Fail(suite_file.string(), "score: avg_max_reward needs tasks whose reward is in [0, 1]",
             got.str(), "score: success_rate, or tasks rewarding in [0, 1]");
      }
    }
  }
  const Session& first = *sessions.front();
  const bool full_protocol = !options.episodes.has_value() || *options.episodes == suite.episodes;
  const bool own_policy = first.policy_is_skills_own();
  if (options.record) {
    std::string why;
    if (!full_protocol)
      why = "a smoke run (--episodes " + std::to_string(episodes) + " of " +
            std::to_string(suite.episodes) + ")";
    if (shard.count > 1)
      why = "one shard (" + std::to_string(shard.index) + "/" + std::to_string(shard.count) +
            "); merge the shards, then record";
    if (!own_policy) why = "a --policy override (" + std::string(first.policy().name) + ")";
    if (!why.empty()) {
      Fail("--record", "only a full-protocol run of the skill's own policy is recorded", why,
           "all " + std::to_string(suite.episodes) + " episodes of " + suite.id +
               ", no --policy, no --shard");
    }
    // A destination that leads out of the skill folder is refused now, not after the run.
    CheckRecordable(first.skill()->file, suite.id);
  }

  // Where this run writes: its result, its journal.
  const std::string skill_dir =
      first.skill() ? first.skill()->file.parent_path().filename().string() : first.embodiment();
  if (options.resume && options.out.empty()) {
    Fail("--resume", "a resume needs the interrupted run's folder", "no folder",
         "--resume OUT_DIR, or --out OUT_DIR --resume");
  }
  const fs::path out_dir =
      options.out.empty()
          ? ws.root / "results" / "runs" / (suite.id + "__" + skill_dir + "__" + UtcStamp())
          : fs::path(options.out);

  // What decides the results, hashed: a resume must continue the same run.
  nlohmann::json hashes = nlohmann::json::object();
  for (const auto& s : sessions) hashes.update(s->SceneFileHashes());
  const std::string suite_sha = Sha256File(suite_file);
  const std::string weights_sha = first.policy_weights_sha256();
  // The size rendered, which is the suite's unless the skill's model fixes its own.
  const nlohmann::json render = {{"width", first.render().width},
                                 {"height", first.render().height},
                                 {"shadows", suite.render.shadows},
                                 {"msaa_samples", suite.render.msaa_samples}};
  const nlohmann::json latency = LatencyToJson(first.rollout().latency);
  const nlohmann::json identity = {
      {"journal", 1},
      {"suite", suite.id},
      {"skill", first.skill() ? nlohmann::json(first.skill()->manifest.name) : nullptr},
      {"policy", first.policy().name},
      {"tasks", suite.tasks},
      {"episodes_per_task", episodes},
      {"base_seed", suite.base_seed},
      {"max_steps", first.rollout().max_steps},
      {"shard", {{"index", shard.index}, {"count", shard.count}}},
      {"render", render},
      {"latency", latency},
      {"scene_sha256", hashes},
      {"suite_sha256", suite_sha},
      {"policy_weights_sha256", weights_sha}};

  // Work items: (task, episode index) of this shard, in a fixed order.
  struct Item {
    std::size_t task;
    int index;
  };
  std::vector<Item> items;
  for (std::size_t t = 0; t < sessions.size(); ++t) {
    for (int i = 0; i < episodes; ++i) {
      if (i % shard.count == shard.index) items.push_back({t, i});
    }
  }
  std::vector<EpisodeRecord> records(items.size());
  std::vector<char> finished(items.size(), 0);

  // The journal: finished episodes of an earlier attempt are not run again.
  std::vector<EpisodeRecord> journaled;
  std::unique_ptr<Journal> journal = options.resume ? Journal::Resume(out_dir, identity, &journaled)
                                                    : Journal::Start(out_dir, identity);
  for (EpisodeRecord& rec : journaled) {
    std::size_t k = 0;
    while (k < items.size() &&
           (suite.tasks[items[k].task] != rec.task || items[k].index != rec.index)) {
      ++k;
    }
    if (k == items.size() || finished[k]) {
      Fail(journal->file().string(), "a journaled episode is not one of this run's",
           rec.task + " #" + std::to_string(rec.index), "each episode of this shard once");
    }
    records[k] = std::move(rec);
    finished[k] = 1;
  }
  std::vector<std::size_t> pending;
  for (std::size_t k = 0; k < items.size(); ++k) {
    if (!finished[k]) pending.push_back(k);
  }
  if (options.resume) {
    out << "resuming " << out_dir.string() << ": " << items.size() - pending.size() << " of "
        << items.size() << " episodes journaled, " << pending.size() << " to run\n";
  }

  std::atomic<std::size_t> next{0};
  std::mutex error_mutex;
  std::string worker_error;
  std::string gl_renderer = "none (no camera rendered)";
  Progress progress(err, static_cast<int>(pending.size()), options.progress_bar);
  const int jobs = std::min<int>(options.jobs, std::max<int>(1, static_cast<int>(pending.size())));
  const auto stopped = [&] {
    return options.interrupt != nullptr && options.interrupt->load(std::memory_order_relaxed);
  };

  // A call that never returns cannot be cancelled: the watchdog ends the process, after the
  // journal holds every finished episode.
  std::unique_ptr<Watchdog> watchdog;
  if (options.watchdog_margin_ms > 0) {
    std::string resume_hint =
        options.command_line.empty() ? std::string("rsim eval ...") : options.command_line;
    if (!options.resume) resume_hint += " --resume " + out_dir.string();
    watchdog = std::make_unique<Watchdog>(
        jobs, std::chrono::milliseconds(options.watchdog_margin_ms),
        [&, resume_hint](int slot, std::chrono::milliseconds running) {
          journal->Quiesce();
          const long k = watchdog->slot(slot)->tag.load();
          std::ostringstream message;
          message << "rsim eval: watchdog: a policy call has not returned after " << running.count()
                  << " ms (hard limit " << first.rollout().latency.HardLimitMs(false)
                  << " ms + margin " << options.watchdog_margin_ms << " ms)";
          if (k >= 0 && static_cast<std::size_t>(k) < items.size()) {
            const Item& item = items[static_cast<std::size_t>(k)];
            message << " in " << suite.tasks[item.task] << " episode #" << item.index << " (seed "
                    << suite.base_seed + item.index << ")";
          }
          message << "; stopping with exit code " << kExitWatchdog << ". The finished episodes "
                  << "are in " << journal->file().string() << "; continue with: " << resume_hint
                  << '\n';
          err << message.str() << std::flush;
          std::_Exit(kExitWatchdog);
        });
  }

  const auto start = Clock::now();
  auto work = [&](int worker_index) {
    try {
      // Each worker owns its EGL context, renderer, mjData, task and policy per task.
      std::map<std::size_t, std::unique_ptr<Worker>> workers;
      CallWatch* watch = watchdog ? watchdog->slot(worker_index) : nullptr;
      for (std::size_t p; !stopped() && (p = next.fetch_add(1)) < pending.size();) {
        const std::size_t k = pending[p];
        const Item& item = items[k];
        auto& w = workers[item.task];
        if (!w) {
          w = std::make_unique<Worker>(*sessions[item.task]);
          w->runner().set_stop(options.interrupt);
          w->runner().set_watch(watch);
          if (w->frames() && worker_index == 0) {
            std::lock_guard<std::mutex> lock(error_mutex);
            gl_renderer = w->frames()->context().gl_renderer();
          }
        }
        if (watch != nullptr) watch->tag.store(static_cast<long>(k));
        const std::uint64_t seed = static_cast<std::uint64_t>(suite.base_seed + item.index);
        EpisodeRecord rec{suite.tasks[item.task], item.index, w->Run(seed)};
        if (rec.result.interrupted) break;  // not finished: neither journaled nor reported
        journal->Append(rec);
        records[k] = std::move(rec);
        finished[k] = 1;
        progress.Done(records[k]);
      }
    } catch (const std::exception& e) {
      std::lock_guard<std::mutex> lock(error_mutex);
      worker_error = e.what();
      next = pending.size();  // stop the others
    }
  };
  std::vector<std::thread> threads;
  for (int j = 1; j < jobs; ++j) threads.emplace_back(work, j);
  work(0);
  for (auto& t : threads) t.join();
  watchdog.reset();
  if (!worker_error.empty()) throw Error("evaluation worker failed: " + worker_error);
  const double wall_s = std::chrono::duration<double>(Clock::now() - start).count();
  std::vector<EpisodeRecord> done;
  for (std::size_t k = 0; k < items.size(); ++k) {
    if (finished[k]) done.push_back(records[k]);
  }
  const bool partial = done.size() < items.size();

  // The results file.
  nlohmann::json j;
  j["kind"] = "suite";
  j["suite"] = suite.id;
  j["skill"] = first.skill() ? nlohmann::json(first.skill()->manifest.name) : nullptr;
  j["embodiment"] = suite.embodiment;
  j["tasks"] = suite.tasks;
  j["policy"] = first.policy().name;
  j["policy_is_skills_own"] = own_policy;
  if (partial) j["partial"] = true;
  j["protocol"] = {{"episodes_per_task", episodes},
                   {"suite_episodes_per_task", suite.episodes},
                   {"base_seed", suite.base_seed},
                   {"max_steps", first.rollout().max_steps},
                   {"full_protocol", full_protocol && shard.count == 1},
                   {"shard", {{"index", shard.index}, {"count", shard.count}}},
                   {"render", render},
                   {"jobs", jobs}};
  j["latency"] = latency;
  nlohmann::json prov = BaseProvenance(options.command_line);
  prov["gl_renderer"] = gl_renderer;
  prov["scene_sha256"] = hashes;
  prov["suite_sha256"] = suite_sha;
  if (!weights_sha.empty()) prov["policy_weights_sha256"] = weights_sha;
  if (first.skill()) {
    prov["manifest_sha256"] =
        Sha256Hex(ConfinedFolder(first.skill()->skill_dir)
                      .Read(fs::absolute(first.skill()->file), manifest::YamlLimits{}.max_bytes));
  }
  if (options.resume) prov["resumed_episodes"] = items.size() - pending.size();
  j["provenance"] = prov;
  j["episodes"] = nlohmann::json::array();
  for (const auto& rec : done) j["episodes"].push_back(EpisodeToJson(rec));
  j["summary"] = SuiteAggregates(done, suite.tasks, wall_s, suite.score);

  WriteJsonAtomically(out_dir / "result.json", j);
  out << "suite " << suite.id << ": " << (first.skill() ? first.skill()->manifest.name : "-")
      << " with " << first.policy().name << ", " << done.size() << " episodes on " << jobs
      << " worker(s) in " << std::fixed << std::setprecision(1) << wall_s << " s\n";
  for (const auto& [task, agg] : j["summary"]["per_task"].items()) {
    out << "  " << task << ": " << agg["successes"].get<int>() << "/" << agg["episodes"].get<int>()
        << " = " << 100 * agg["success_rate"].get<double>() << "% (95% Wilson "
        << 100 * agg["success_rate_wilson95"][0].get<double>() << "-"
        << 100 * agg["success_rate_wilson95"][1].get<double>() << "%)\n";
  }
  out << "  score " << std::setprecision(4) << j["summary"]["score"].get<double>() << " ("
      << suite.score << ")" << std::defaultfloat << "  ->  " << (out_dir / "result.json").string()
      << '\n';
  if (partial) {
    out << "  interrupted: " << done.size() << " of " << items.size()
        << " episodes finished (partial results, nothing recorded); continue with --resume "
        << out_dir.string() << '\n';
    return j;
  }

  if (options.record) {
    const fs::path record = RecordResult(first.skill()->file, ws.ManifestContext(), suite.id, j);
    out << "  recorded " << suite.id << " = " << j["summary"]["score"].get<double>() << " in "
        << first.skill()->file.string() << " (record: " << record.string() << ")\n";
  }
  return j;
}

int EvalCommand(const Workspace& ws, const EvalOptions& options, std::ostream& out,
                std::ostream& err) {
  try {
    // SIGINT: finish nothing more, write the partial results, exit 130.
    InterruptScope interrupt;
    EvalOptions with_interrupt = options;
    with_interrupt.interrupt = &InterruptScope::flag();
    const nlohmann::json result = RunEvaluation(ws, with_interrupt, out, err);
    if (result.value("partial", false)) return kExitInterrupted;
  } catch (const MismatchError& e) {
    err << "rsim eval: " << e.what() << '\n';
    return kExitMismatch;
  } catch (const PolicyUnavailable& e) {
    err << "rsim eval: " << e.what() << '\n';
    return kExitBadInput;
  }
  return kExitOk;
}

nlohmann::json MergeShards(const std::vector<nlohmann::json>& shards) {
  if (shards.empty()) Fail("rsim merge", "no shard files", "", "at least one result.json");
  const nlohmann::json& first = shards.front();
  const int count = first["protocol"]["shard"]["count"].get<int>();
  std::vector<bool> seen(static_cast<std::size_t>(count), false);
  std::vector<EpisodeRecord> records;
  double wall_s = 0;
  for (const auto& s : shards) {
    if (s.value("partial", false)) {
      Fail("rsim merge", "a shard was interrupted (partial results)",
           "shard " + s["protocol"]["shard"]["index"].dump(),
           "complete shards; finish it with rsim eval ... --resume OUT_DIR");
    }
    for (const char* key : {"suite", "skill", "policy", "embodiment"}) {
      if (s[key] != first[key]) {
        Fail("rsim merge", std::string("shards disagree on ") + key, s[key].dump(),
             first[key].dump());
      }
    }
    if (s["provenance"]["scene_sha256"] != first["provenance"]["scene_sha256"] ||
        s["provenance"]["suite_sha256"] != first["provenance"]["suite_sha256"]) {
      Fail("rsim merge", "shards ran on different scene or suite files", "",
           "one code and data revision");
    }
    const int k = s["protocol"]["shard"]["index"].get<int>();
    if (s["protocol"]["shard"]["count"].get<int>() != count || k < 0 || k >= count || seen[k]) {
      Fail("rsim merge", "shard set is not 0..N-1 of one N",
           std::to_string(k) + "/" + s["protocol"]["shard"]["count"].dump(),
           "each of 0/" + std::to_string(count) + " .. " + std::to_string(count - 1) + "/" +
               std::to_string(count) + " once");
    }
    seen[k] = true;
    for (const auto& e : s["episodes"])
      records.push_back(EpisodeFromJson(e, "shard " + std::to_string(k)));
    wall_s = std::max(wall_s, s["summary"]["wall_s"].get<double>());
  }
  for (int k = 0; k < count; ++k) {
    if (!seen[k])
      Fail("rsim merge", "missing shard", std::to_string(k) + "/" + std::to_string(count),
           "every shard");
  }
  // The single run's order: task by task, episode index ascending.
  const std::vector<std::string> tasks = first["tasks"].get<std::vector<std::string>>();
  std::sort(records.begin(), records.end(), [&](const EpisodeRecord& a, const EpisodeRecord& b) {
    const auto ta = std::find(tasks.begin(), tasks.end(), a.task) - tasks.begin();
    const auto tb = std::find(tasks.begin(), tasks.end(), b.task) - tasks.begin();
    return std::tie(ta, a.index) < std::tie(tb, b.index);
  });
  nlohmann::json merged = first;
  merged["protocol"]["shard"] = {{"index", 0}, {"count", 1}};
  merged["protocol"]["merged_from_shards"] = count;
  merged["protocol"]["full_protocol"] =
      first["protocol"]["episodes_per_task"] == first["protocol"]["suite_episodes_per_task"];
  merged["episodes"] = nlohmann::json::array();
  for (const auto& r : records) merged["episodes"].push_back(EpisodeToJson(r));
  // Shards written before suites named their score metric scored the success rate.
  merged["summary"] = SuiteAggregates(records, tasks, wall_s,
                                      first["summary"].value("score_metric", "success_rate"));
  return merged;
}

namespace {

class EvalCliCommand : public Command {
 public:
  CLI::App* Register(CLI::App& app) override {
    CLI::App* c = app.add_subcommand(
        "eval", "Evaluate a skill on a benchmark suite over N workers (same results for any N)");
    c->add_option("--skill", options_.skill, "Skill name under rskills/, folder or rskill.yaml")
        ->required();
    c->add_option("--suite", options_.suite, "Suite id (eval/suites/<id>.yaml)")->required();
    c->add_option("--jobs", options_.jobs, "Worker threads")->capture_default_str();
    c->add_option("--episodes", options_.episodes,
                  "Episodes per task (fewer than the suite's is a smoke run: never recorded)");
    c->add_option("--policy", options_.policy, "A registered policy instead of the skill's own");
    c->add_option("--out", options_.out, "Output folder (default: results/runs/...)");
    c->add_flag("--record", options_.record,
                "Write rskills/<skill>/eval/<suite>.json and the manifest's benchmarks entry "
                "(full-protocol runs of the skill's own policy only)");
    c->add_option("--shard", options_.shard,
                  "K/N: run episodes i with i mod N == K (default: from Slurm or Kubernetes "
                  "Indexed Job variables, else 0/1)");
    AddRendererOption(*c, options_.renderer);
    resume_ = c->add_option("--resume", resume_dir_,
                            "Continue the interrupted run in OUT_DIR (or in --out) from its "
                            "journal; the result equals an uninterrupted run's")
                  ->expected(0, 1);
    return c;
  }
  int Run(const Workspace& ws, const std::string& command_line, std::ostream& out,
          std::ostream& err) override {
    options_.command_line = command_line;
    if (resume_->count() > 0) {
      options_.resume = true;
      if (!resume_dir_.empty()) {
        if (!options_.out.empty() && fs::path(options_.out) != fs::path(resume_dir_)) {
          err << "rsim eval: --resume " << resume_dir_ << " and --out " << options_.out
              << " name different folders; expected one run folder\n";
          return kExitBadInput;
        }
        options_.out = resume_dir_;
      }
    }
    return EvalCommand(ws, options_, out, err);
  }

 private:
  EvalOptions options_;
  std::string resume_dir_;
  CLI::Option* resume_ = nullptr;
};

class MergeCliCommand : public Command {
 public:
  CLI::App* Register(CLI::App& app) override {
    CLI::App* c = app.add_subcommand(
        "merge", "Merge shard results (rsim eval --shard K/N) into the single run's result");
    c->add_option("--out", out_, "Merged result.json to write")->required();
    c->add_option("shards", inputs_, "Shard result.json files")->required();
    return c;
  }
  int Run(const Workspace&, const std::string&, std::ostream& out, std::ostream&) override {
    std::vector<nlohmann::json> shards;
    for (const auto& f : inputs_) shards.push_back(ReadJsonFile(f));
    const nlohmann::json merged = MergeShards(shards);
    WriteJsonAtomically(out_, merged);
    out << "merged " << shards.size() << " shards (" << merged["episodes"].size()
        << " episodes, score " << merged["summary"]["score"].get<double>() << ") into " << out_
        << '\n';
    return kExitOk;
  }
  bool needs_workspace() const override { return false; }

 private:
  std::string out_;
  std::vector<std::string> inputs_;
};

}  // namespace

std::unique_ptr<Command> MakeEvalCommand() { return std::make_unique<EvalCliCommand>(); }
std::unique_ptr<Command> MakeMergeCommand() { return std::make_unique<MergeCliCommand>(); }

}  // namespace rsim::eval
