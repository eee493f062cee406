#include "eval/report.h"

#include <algorithm>
#include <iomanip>
#include <optional>
#include <tuple>

#include "core/confined_folder.h"
#include "core/error.h"
#include "eval/results.h"
#include "manifest/yaml_document.h"
#include "sim/egl_context.h"

namespace rsim::eval {
namespace {

namespace fs = std::filesystem;

// Bad input found here: where, what, the offending value, the rule.
[[noreturn]] void Fail(std::string where, std::string what, std::string got, std::string expected) {
  ThrowInputError(std::move(where), std::move(what), std::move(expected), {}, std::move(got));
}

nlohmann::json Provenance(const EvalPlan& plan, const Execution& run, const EvalOptions& options) {
  nlohmann::json prov = BaseProvenance(options.command_line);
  prov["gl_renderer"] = run.gl_renderer;
  prov["gl_version"] = run.gl_version;
  prov["mesa_version"] = sim::MesaVersion(run.gl_version);
  prov["scene_sha256"] = plan.scene_sha256;
  prov["suite_sha256"] = plan.suite_sha256;
  if (const auto& reference = plan.suite.reference) {
    // Which reference this run reproduces, with the pinned scene files it was checked against.
    prov["reference"] = {
        {"benchmark", reference->benchmark},       {"package", reference->package},
        {"version", reference->version},           {"protocol", reference->protocol},
        {"scene_sha256", reference->scene_sha256}, {"parity_test", reference->parity_test}};
  }
  if (!plan.policy_weights_sha256.empty())
    prov["policy_weights_sha256"] = plan.policy_weights_sha256;
  if (const auto& skill = plan.first().skill()) {
    prov["manifest_sha256"] =
        Sha256Hex(ConfinedFolder(skill->skill_dir)
                      .Read(fs::absolute(skill->file), manifest::YamlLimits{}.max_bytes));
  }
  if (options.resume) prov["resumed_episodes"] = run.resumed;
  return prov;
}

}  // namespace

nlohmann::json SuiteResult(const EvalPlan& plan, const Execution& run, const EvalOptions& options) {
  const Session& first = plan.first();
  const std::vector<EpisodeRecord> done = run.Finished();
  nlohmann::json j;
  j["kind"] = "suite";
  j["suite"] = plan.suite.id;
  j["skill"] = plan.skill_name();
  j["embodiment"] = plan.suite.embodiment;
  j["tasks"] = plan.suite.tasks;
  j["policy"] = plan.policy_name();
  j["policy_is_skills_own"] = first.policy_is_skills_own();
  if (run.partial()) j["partial"] = true;
  j["protocol"] = {{"episodes_per_task", plan.episodes},
                   {"suite_episodes_per_task", plan.suite.episodes},
                   {"base_seed", plan.suite.base_seed},
                   {"max_steps", first.rollout().max_steps},
                   {"full_protocol", plan.full_protocol && plan.shard.count == 1},
                   {"shard", {{"index", plan.shard.index}, {"count", plan.shard.count}}},
                   {"render", plan.render},
                   {"jobs", run.jobs}};
  j["latency"] = plan.latency;
  j["provenance"] = Provenance(plan, run, options);
  j["episodes"] = nlohmann::json::array();
  for (const auto& rec : done) j["episodes"].push_back(EpisodeToJson(rec));
  j["summary"] = SuiteAggregates(done, plan.suite.tasks, run.wall_s, plan.suite.score);
  return j;
}

void PrintSuiteSummary(std::ostream& out, const nlohmann::json& result,
                       const fs::path& result_file) {
  const nlohmann::json& summary = result["summary"];
  const std::size_t done = result["episodes"].size();
  out << "suite " << result["suite"].get<std::string>() << ": "
      << (result["skill"].is_string() ? result["skill"].get<std::string>() : "-") << " with "
      << result["policy"].get<std::string>() << ", " << done << " episodes on "
      << result["protocol"]["jobs"].get<int>() << " worker(s) in " << std::fixed
      << std::setprecision(1) << summary["wall_s"].get<double>() << " s\n";
  for (const auto& [task, agg] : summary["per_task"].items()) {
    out << "  " << task << ": " << agg["successes"].get<int>() << "/" << agg["episodes"].get<int>()
        << " = " << 100 * agg["success_rate"].get<double>() << "% (95% Wilson "
        << 100 * agg["success_rate_wilson95"][0].get<double>() << "-"
        << 100 * agg["success_rate_wilson95"][1].get<double>() << "%)\n";
  }
  out << "  score " << std::setprecision(4) << summary["score"].get<double>() << " ("
      << summary.value("score_metric", "success_rate") << ")" << std::defaultfloat << "  ->  "
      << result_file.string() << '\n';
  if (result.value("partial", false)) {
    // This shard's share of the suite: episodes i < E with i mod N == K, for every task.
    const auto& protocol = result["protocol"];
    const int per_task = protocol["episodes_per_task"].get<int>();
    const int n = protocol["shard"]["count"].get<int>();
    const int k = protocol["shard"]["index"].get<int>();
    const std::size_t planned =
        static_cast<std::size_t>((per_task - k + n - 1) / n) * result["tasks"].size();
    out << "  interrupted: " << done << " of " << planned
        << " episodes finished (partial results, nothing recorded); continue with --resume "
        << result_file.parent_path().string() << '\n';
  }
}

nlohmann::json MergeShards(const std::vector<nlohmann::json>& shards,
                           const std::vector<std::string>& sources) {
  if (shards.empty()) Fail("rsim merge", "no shard files", "", "at least one result.json");
  const auto source = [&](std::size_t i) {
    return i < sources.size() ? sources[i] : "shard input " + std::to_string(i + 1);
  };
  const nlohmann::json& first = shards.front();
  const int count = first["protocol"]["shard"]["count"].get<int>();
  // Which input holds each shard, for "duplicated" and "missing".
  std::vector<std::optional<std::size_t>> holder(static_cast<std::size_t>(count));
  std::vector<EpisodeRecord> records;
  double wall_s = 0;
  for (std::size_t i = 0; i < shards.size(); ++i) {
    const nlohmann::json& s = shards[i];
    const std::string name = "shard " + s["protocol"]["shard"]["index"].dump() + "/" +
                             s["protocol"]["shard"]["count"].dump() + " (" + source(i) + ")";
    if (s.value("partial", false)) {
      Fail("rsim merge", "a shard was interrupted (partial results)", name,
           "complete shards; finish it with rsim eval ... --resume OUT_DIR");
    }
    for (const char* key : {"suite", "skill", "policy", "embodiment"}) {
      if (s[key] != first[key]) {
        Fail("rsim merge", std::string("shards disagree on ") + key, s[key].dump() + " in " + name,
             first[key].dump() + ", as in " + source(0));
      }
    }
    const nlohmann::json& p = s["provenance"];
    const nlohmann::json& p0 = first["provenance"];
    if (p["scene_sha256"] != p0["scene_sha256"] || p["suite_sha256"] != p0["suite_sha256"]) {
      Fail("rsim merge", "shards ran on different scene or suite files", name,
           "one code and data revision, as in " + source(0));
    }
    // The model files and the code: shards of one run ran the same weights on the same build
    // (a merged result stands for one revision; its record names one kernel path).
    for (const char* key : {"policy_weights_sha256", "manifest_sha256", "git_revision",
                            "fingerprint", "kernel_path", "mujoco_version"}) {
      if (p.value(key, nlohmann::json()) != p0.value(key, nlohmann::json())) {
        Fail("rsim merge", std::string("shards disagree on provenance.") + key,
             p.value(key, nlohmann::json()).dump() + " in " + name,
             p0.value(key, nlohmann::json()).dump() + ", as in " + source(0));
      }
    }
    const int k = s["protocol"]["shard"]["index"].get<int>();
    if (s["protocol"]["shard"]["count"].get<int>() != count || k < 0 || k >= count) {
      Fail("rsim merge", "shard set is not 0..N-1 of one N", name,
           "each of 0/" + std::to_string(count) + " .. " + std::to_string(count - 1) + "/" +
               std::to_string(count) + " once");
    }
    if (holder[k]) {
      Fail("rsim merge", "duplicated shard", name,
           "each shard once; " + source(*holder[k]) + " holds it too");
    }
    holder[k] = i;
    for (const auto& e : s["episodes"])
      records.push_back(EpisodeFromJson(e, "shard " + std::to_string(k)));
    wall_s = std::max(wall_s, s["summary"]["wall_s"].get<double>());
  }
  for (int k = 0; k < count; ++k) {
    if (!holder[k])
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

}  // namespace rsim::eval
