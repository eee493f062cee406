#include "eval/submit_command.h"

#include <CLI/CLI.hpp>

#include <ctime>

#include <nlohmann/json.hpp>

#include "core/error.h"
#include "eval/batch_jobs.h"
#include "eval/cli.h"
#include "eval/command.h"
#include "eval/plan.h"
#include "eval/results.h"
#include "eval/subprocess.h"
#include "eval/writeback.h"

namespace rsim::eval {
namespace {

namespace fs = std::filesystem;

std::string UtcNow() {
  const std::time_t now = std::time(nullptr);
  char stamp[32];
  std::strftime(stamp, sizeof(stamp), "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&now));
  return stamp;
}

}  // namespace

std::string SubmitBatchScript(const std::vector<std::string>& argv) {
  const ProcessOutput p = RunProcess(argv);
  std::string id = p.out.substr(0, p.out.find_first_of(";\n"));
  if (p.exit_code != 0 || id.empty() || id.find_first_not_of("0123456789") != std::string::npos) {
    std::string command;
    for (const std::string& a : argv) command += (command.empty() ? "" : " ") + a;
    throw Error(command + " failed (exit " + std::to_string(p.exit_code) +
                "): " + (p.err.empty() ? p.out : p.err));
  }
  return id;
}

ShardedRun PlanSubmission(const Workspace& ws, const SubmitOptions& o) {
  if (o.shards < 1) {
    ThrowInputError("--shards", "too few shards", "1 or more", {}, std::to_string(o.shards));
  }
  if (o.jobs < 1)
    ThrowInputError("--jobs", "too few workers", "1 or more", {}, std::to_string(o.jobs));
  EvalOptions eval;
  eval.skill = o.skill;
  eval.suite = o.suite;
  eval.jobs = o.jobs;
  eval.episodes = o.episodes;
  eval.policy = o.policy;
  eval.policy_mapping = o.policy_mapping;
  eval.renderer = o.renderer;
  eval.shard = "0/" + std::to_string(o.shards);
  eval.out = o.out;
  const EvalPlan plan = PlanEvaluation(ws, eval);
  if (o.shards > plan.episodes) {
    ThrowInputError("--shards", "more shards than episodes per task",
                    "at most " + std::to_string(plan.episodes) + " (the episodes of each task)", {},
                    std::to_string(o.shards));
  }
  const fs::path manifest = plan.first().skill()->file;
  if (o.record) {
    if (!plan.full_protocol || !o.policy.empty()) {
      ThrowInputError("--record", "only a full-protocol run of the skill's own policy is recorded",
                      "no --episodes fewer than the suite's, no --policy", {},
                      !o.policy.empty() ? "--policy " + o.policy
                                        : "--episodes " + std::to_string(plan.episodes));
    }
    CheckRecordable(manifest, plan.suite.id);
  }
  if (o.gate && !ReadRecord(manifest, plan.suite.id)) {
    ThrowInputError("--gate", "no record to gate against",
                    "a recorded " + plan.suite.id + " for " + manifest.parent_path().string(),
                    "record one first: rsim eval --skill " + o.skill + " --suite " + o.suite +
                        " --record, or drop --gate");
  }

  ShardedRun run{.skill = o.skill,
                 .suite = plan.suite.id,
                 .shards = o.shards,
                 .jobs = o.jobs,
                 .episodes = o.episodes,
                 .policy = o.policy,
                 .policy_mapping = o.policy_mapping,
                 .renderer = o.renderer,
                 .partition = o.partition,
                 .time_limit = o.time_limit,
                 .gate = o.gate,
                 .record = o.record};
  run.root = fs::absolute(ws.root).lexically_normal();
  run.rsim = fs::read_symlink("/proc/self/exe");
  if (o.scheduler == "k8s") {
    // In the pod: rsim where the image built it, OUT on the volume mounted at /results.
    run.root = fs::path(o.image_root).lexically_normal();
    run.rsim = run.root / "build" / "eval" / "rsim";
    run.out = o.out.empty() ? fs::path("/results") / plan.out_dir.filename()
                            : fs::path(o.out).lexically_normal();
    if (!run.out.string().starts_with("/results/")) {
      ThrowInputError("--out", "a folder outside the Job's results volume",
                      "a folder under /results (the PersistentVolumeClaim's mount)", {},
                      run.out.string());
    }
  } else {
    run.out = fs::absolute(plan.out_dir).lexically_normal();
  }
  CheckBatchPath("--out", run.out);
  CheckBatchPath("the workspace (RSIM_ROOT)", run.root);
  CheckBatchPath("the rsim binary", run.rsim);
  return run;
}

SubmittedJobs SubmitSlurm(const ShardedRun& run, const SubmitOptions& o, std::ostream& out) {
  const fs::path scripts = run.out / "slurm";
  const fs::path array_script = scripts / "array.sbatch";
  const fs::path merge_script = scripts / "merge.sbatch";
  if (o.dry_run) {
    out << "# " << array_script.string() << "\n"
        << SlurmArrayScript(run) << "\n# " << merge_script.string() << "\n"
        << SlurmMergeScript(run) << "\n# submitted as:\n"
        << "#   sbatch --parsable " << array_script.string() << "   (prints the array's job id)\n"
        << "#   sbatch --parsable --dependency=afterany:<array job id> " << merge_script.string()
        << "\n";
    return {};
  }
  std::error_code ec;
  if (fs::exists(run.out) && !fs::is_empty(run.out, ec)) {
    ThrowInputError("--out", "the folder holds an earlier run", "a new or empty folder",
                    "choose another --out, or remove it", run.out.string());
  }
  if (!OnPath("sbatch")) {
    throw Error(
        "rsim submit slurm: sbatch not found on PATH; run it where Slurm's client commands are "
        "(a login or submit node), or print the scripts with --dry-run");
  }
  fs::create_directories(scripts);
  for (int k = 0; k < run.shards; ++k) fs::create_directories(ShardDir(run, k));
  WriteFileAtomically(array_script, SlurmArrayScript(run));
  WriteFileAtomically(merge_script, SlurmMergeScript(run));

  const std::string array_job = SubmitBatchScript({"sbatch", "--parsable", array_script.string()});
  std::string merge_job;
  try {
    merge_job = SubmitBatchScript(
        {"sbatch", "--parsable", "--dependency=afterany:" + array_job, merge_script.string()});
  } catch (const Error&) {
    // Shards without their merge would run for nothing.
    RunProcess({"scancel", array_job});
    throw;
  }
  const nlohmann::json jobs = {{"scheduler", "slurm"},
                               {"array_job", array_job},
                               {"merge_job", merge_job},
                               {"shards", run.shards},
                               {"skill", run.skill},
                               {"suite", run.suite},
                               {"merged", (run.out / "merged.json").string()},
                               {"submitted_utc", UtcNow()},
                               {"command", o.command_line}};
  WriteJsonAtomically(scripts / "jobs.json", jobs);
  out << "submitted " << JobName(run) << ": array job " << array_job << " (" << run.shards
      << " shards, " << run.jobs << " CPU" << (run.jobs == 1 ? "" : "s") << " each) and merge job "
      << merge_job << " (afterany:" << array_job << ")\n"
      << "  shards: " << run.out.string() << "/shard-K/ (log: slurm.out there)\n"
      << "  merged: " << (run.out / "merged.json").string()
      << " (log: " << (run.out / "merge.out").string() << ")\n"
      << "  watch:  squeue -j " << array_job << "," << merge_job << "\n";
  return {.array_job = array_job, .merge_job = merge_job};
}

int SubmitCommand(const Workspace& ws, const SubmitOptions& o, std::ostream& out, std::ostream&) {
  if (o.scheduler == "k8s" && !o.dry_run) {
    ThrowInputError("rsim submit k8s", "rsim prints the Job and leaves applying it to kubectl",
                    "--dry-run", "rsim submit k8s ... --dry-run | kubectl apply -f -");
  }
  const ShardedRun run = PlanSubmission(ws, o);
  if (o.scheduler == "k8s") {
    out << KubernetesIndexedJob(run, o.image, o.claim);
    return kExitOk;
  }
  SubmitSlurm(run, o, out);
  return kExitOk;
}

void AddSubmitFlags(CLI::App& c, SubmitOptions& o) {
  c.add_option("scheduler", o.scheduler, "slurm (sbatch a job array and its merge job) or k8s")
      ->required()
      ->check(CLI::IsMember({"slurm", "k8s"}));
  c.add_option("--skill", o.skill, "Skill name under rskills/, folder or rskill.yaml")->required();
  c.add_option("--suite", o.suite, "Suite id (eval/suites/<id>.yaml)")->required();
  c.add_option("--shards", o.shards, "N: array tasks, task K running rsim eval --shard K/N")
      ->required();
  c.add_option("--jobs", o.jobs, "Worker threads (and CPUs) per shard")->capture_default_str();
  c.add_option("--episodes", o.episodes,
               "Episodes per task (fewer than the suite's is a smoke run: never recorded)");
  c.add_option("--policy", o.policy,
               "A registered policy instead of the skill's own, or ws://HOST:PORT");
  AddPolicyMappingOption(c, o.policy_mapping);
  AddRendererOption(c, o.renderer);
  c.add_option("--partition", o.partition, "slurm: the partition (default: the cluster's)");
  c.add_option("--time", o.time_limit, "slurm: each shard's time limit, e.g. 30:00");
  c.add_option("--out", o.out,
               "Shard folders, logs and merged.json: on a file system every node sees (default: "
               "results/runs/<suite>__<skill>__<utc>; k8s: under /results)");
  c.add_flag("--gate", o.gate,
             "The merge job gates the merged result against the skill's record (exit 1 on a drop "
             "or drift, nothing recorded)");
  c.add_flag("--record", o.record,
             "The merge job records the merged result (full-protocol runs of the skill's own "
             "policy only)");
  c.add_flag("--dry-run", o.dry_run, "Print the batch scripts (k8s: the Job) and submit nothing");
  c.add_option("--image", o.image, "k8s: the container image with rsim built in it")
      ->capture_default_str();
  c.add_option("--image-root", o.image_root, "k8s: where the image holds rsim's checkout")
      ->capture_default_str();
  c.add_option("--claim", o.claim, "k8s: the PersistentVolumeClaim mounted at /results")
      ->capture_default_str();
}

}  // namespace rsim::eval
