#include "eval/eval_command.h"

#include "core/error.h"
#include "eval/cli.h"
#include "eval/command.h"
#include "eval/execute.h"
#include "eval/interrupt.h"
#include "eval/plan.h"
#include "eval/report.h"
#include "eval/results.h"
#include "eval/writeback.h"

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
  c.add_option("--skill", e.skill, "Skill name under rskills/, folder or rskill.yaml")->required();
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
  c.add_option("shards", o.inputs, "Shard result.json files")->required();
}

int MergeCommand(const Workspace&, const MergeOptions& o, std::ostream& out, std::ostream&) {
  std::vector<nlohmann::json> shards;
  for (const auto& f : o.inputs) shards.push_back(ReadJsonFile(f));
  const nlohmann::json merged = MergeShards(shards);
  WriteJsonAtomically(o.out, merged);
  out << "merged " << shards.size() << " shards (" << merged["episodes"].size()
      << " episodes, score " << merged["summary"]["score"].get<double>() << ") into " << o.out
      << '\n';
  return kExitOk;
}

}  // namespace rsim::eval
