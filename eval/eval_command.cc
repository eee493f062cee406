#include "eval/eval_command.h"

#include "core/error.h"
#include "eval/cli.h"
#include "eval/command.h"
#include "eval/execute.h"
#include "eval/gate.h"
#include "eval/interrupt.h"
#include "eval/plan.h"
#include "eval/report.h"
#include "eval/results.h"
#include "eval/writeback.h"
#include "manifest/manifest.h"

namespace rsim::eval {

namespace fs = std::filesystem;

nlohmann::json RunEvaluation(const Workspace& ws, const EvalOptions& options, std::ostream& out,
                             std::ostream& err) {
  const EvalPlan plan = PlanEvaluation(ws, options);
  const Execution run = ExecutePlan(plan, options, out, err);
  const nlohmann::json result = SuiteResult(plan, run, options);
  const fs::path result_file = plan.out_dir / "result.json";
  WriteJsonAtomically(result_file, result);
  PrintSuiteSummary(out, result, result_file);
  if (options.record && !run.partial()) {
    const auto& skill = plan.first().skill();
    const fs::path record = RecordResult(skill->file, ws.ManifestContext(), plan.suite.id, result);
    out << "  recorded " << plan.suite.id << " = " << result["summary"]["score"].get<double>()
        << " in " << skill->file.string() << " (record: " << record.string() << ")\n";
  }
  return result;
}

int EvalCommand(const Workspace& ws, const EvalOptions& options, std::ostream& out,
                std::ostream& err) {
  // SIGINT: finish nothing more, write the partial results, exit 130.
  InterruptScope interrupt;
  EvalOptions with_interrupt = options;
  with_interrupt.interrupt = &InterruptScope::flag();
  const nlohmann::json result = RunEvaluation(ws, with_interrupt, out, err);
  if (result.value("partial", false)) return kExitInterrupted;
  return kExitOk;
}

void AddEvalFlags(CLI::App& c, EvalCliOptions& o) {
  EvalOptions& e = o.eval;
  c.add_option("--skill", e.skill,
               "Skill name under rskills/, folder or rskill.yaml (optional with --policy: the "
               "suite's tasks then run that policy on their robot's every action group)");
  c.add_option("--suite", e.suite, "Suite id (eval/suites/<id>.yaml)")->required();
  c.add_option("--jobs", e.jobs, "Worker threads")->capture_default_str();
  c.add_option("--episodes", e.episodes,
               "Episodes per task (fewer than the suite's is a smoke run: never recorded)");
  c.add_option("--policy", e.policy,
               "A registered policy instead of the skill's own, or ws://HOST:PORT for a policy "
               "served over openpi's WebSocket protocol");
  AddPolicyMappingOption(c, e.policy_mapping);
  c.add_option("--out", e.out, "Output folder (default: results/runs/...)");
  c.add_flag("--record", e.record,
             "Write rskills/<skill>/eval/<suite>.json and the manifest's benchmarks entry "
             "(full-protocol runs of the skill's own policy only)");
  c.add_option("--shard", e.shard,
               "K/N: run episodes i with i mod N == K (default: from Slurm or Kubernetes "
               "Indexed Job variables, else 0/1)");
  AddRendererOption(c, e.renderer);
  o.resume = c.add_option("--resume", o.resume_dir,
                          "Continue the interrupted run in OUT_DIR (or in --out) from its "
                          "journal; the result equals an uninterrupted run's")
                 ->expected(0, 1);
}

int RunEvalCli(const Workspace& ws, const EvalCliOptions& o, std::ostream& out, std::ostream& err) {
  EvalOptions eval = o.eval;
  eval.command_line = o.command_line;
  if (o.resume->count() > 0) {
    eval.resume = true;
    if (!o.resume_dir.empty()) {
      if (!eval.out.empty() && fs::path(eval.out) != fs::path(o.resume_dir)) {
        err << "rsim eval: --resume " << o.resume_dir << " and --out " << eval.out
            << " name different folders; expected one run folder\n";
        return kExitBadInput;
      }
      eval.out = o.resume_dir;
    }
  }
  return EvalCommand(ws, eval, out, err);
}

void AddMergeFlags(CLI::App& c, MergeOptions& o) {
  c.add_option("--out", o.out, "Merged result.json to write")->required();
  c.add_option("--skill", o.skill,
               "The skill the shards evaluated (needed by --gate and --record)");
  c.add_flag("--gate", o.gate,
             "Gate the merged result against the skill's record as rsim gate --dynamic does "
             "(exit 1, nothing recorded, unless it passes)");
  c.add_flag("--record", o.record,
             "Record the merged result as rsim eval --record does (full-protocol runs of the "
             "skill's own policy only)");
  c.add_option("shards", o.inputs, "Shard result.json files, or shard folders holding one")
      ->required();
}

int MergeCommand(const Workspace& ws, const MergeOptions& o, std::ostream& out, std::ostream&) {
  if ((o.gate || o.record) && o.skill.empty()) {
    ThrowInputError(o.gate ? "--gate" : "--record", "the skill is not named",
                    "--skill NAME with --gate or --record");
  }
  // A folder stands for its result.json; every shard that did not finish is named at once.
  std::vector<Diagnostic> missing;
  std::vector<nlohmann::json> shards;
  std::vector<std::string> sources;
  for (const auto& input : o.inputs) {
    const fs::path file =
        fs::is_directory(input) ? fs::path(input) / "result.json" : fs::path(input);
    if (!fs::exists(file)) {
      const fs::path log = file.parent_path() / "slurm.out";
      missing.push_back({.file = file.string(),
                         .what = "no shard result: the shard did not finish",
                         .expected = "every shard's result.json",
                         .hint = fs::exists(log) ? "its log: " + log.string() : ""});
      continue;
    }
    shards.push_back(ReadJsonFile(file));
    sources.push_back(file.string());
  }
  if (!missing.empty()) throw InputError(std::move(missing));
  const nlohmann::json merged = MergeShards(shards, sources);
  WriteJsonAtomically(o.out, merged);
  out << "merged " << shards.size() << " shards (" << merged["episodes"].size()
      << " episodes, score " << merged["summary"]["score"].get<double>() << ") into " << o.out
      << '\n';
  if (!o.gate && !o.record) return kExitOk;

  const fs::path manifest = ws.ResolveSkill(o.skill);
  const std::string name = manifest::LoadManifest(manifest, ws.ManifestContext()).manifest.name;
  if (merged["skill"] != name) {
    ThrowInputError("--skill", "the shards evaluated another skill", merged["skill"].dump(), {},
                    o.skill + " (" + name + ")");
  }
  const std::string suite = merged["suite"].get<std::string>();
  const bool own_policy = merged.value("policy_is_skills_own", false);
  if (o.gate) {
    const std::optional<nlohmann::json> record = ReadRecord(manifest, suite);
    if (!record) {
      ThrowInputError("--gate", "no record to gate against",
                      "a recorded " + suite + " for " + name);
    }
    const SuiteVerdict verdict =
        JudgeAgainstRecord(*record, merged, manifest.parent_path().filename().string(), own_policy);
    out << "gate " << suite << ": " << verdict.Message() << '\n';
    if (verdict.verdict != Verdict::kPass) return kExitGateFailed;
  }
  if (o.record) {
    if (!merged["protocol"].value("full_protocol", false) || !own_policy) {
      ThrowInputError("--record", "only a full-protocol run of the skill's own policy is recorded",
                      "shards of rsim eval without --episodes or --policy");
    }
    const fs::path record = RecordResult(manifest, ws.ManifestContext(), suite, merged);
    out << "  recorded " << suite << " = " << merged["summary"]["score"].get<double>() << " in "
        << manifest.string() << " (record: " << record.string() << ")\n";
  }
  return kExitOk;
}

}  // namespace rsim::eval
