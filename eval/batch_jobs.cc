#include "eval/batch_jobs.h"

#include <algorithm>
#include <sstream>

#include "core/error.h"
#include "core/strings.h"

namespace rsim::eval {
namespace {

namespace fs = std::filesystem;

// A value as one shell word: bare when it needs no quoting, else single-quoted.
std::string Word(const std::string& text) {
  const bool bare = !text.empty() && std::all_of(text.begin(), text.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) ||
           std::string_view("_-./:=,+@").find(c) != std::string_view::npos;
  });
  return bare ? text : ShellQuote(text);
}

// The lines every shard runs, whatever the scheduler: `index` is the shell expression of the
// shard's number (Slurm's array task id, Kubernetes' completion index), `attempt` that of the
// attempt's number where the scheduler tells it (empty: it does not).
std::string ShardBody(const ShardedRun& run, const std::string& index, const std::string& attempt) {
  std::ostringstream s;
  s << "shard=" << index << "\n"
    << "out=" << run.out.string() << "/shard-$shard\n"
    << "# A retried task (requeued, preempted, its node lost) continues from its journal.\n"
    << "resume=\"\"\n"
    << "if [ -f \"$out/journal.jsonl\" ]; then resume=--resume; fi\n"
    << "echo \"rsim shard $shard/" << run.shards << ":"
    << (attempt.empty() ? "" : " attempt " + attempt)
    << " on $(hostname) at $(date -u +%FT%TZ) ${resume:-(fresh)}\"\n"
    << "exec " << ShardCommand(run, "$shard") << " $resume\n";
  return s.str();
}

}  // namespace

void CheckBatchPath(const std::string& flag, const fs::path& path) {
  const std::string text = path.string();
  if (!path.is_absolute()) {
    ThrowInputError(flag, "a relative path in a batch script", "an absolute path", {}, text);
  }
  const auto bad = std::find_if(text.begin(), text.end(), [](char c) {
    return std::isspace(static_cast<unsigned char>(c)) ||
           std::string_view("\"'%\\$`").find(c) != std::string_view::npos;
  });
  if (bad != text.end()) {
    ThrowInputError(flag, "a path a batch script's #SBATCH lines cannot carry",
                    "a path without whitespace, quotes, '%', '\\', '$' or '`'",
                    "choose another folder", text);
  }
}

std::string JobName(const ShardedRun& run) {
  return run.suite.starts_with("rsim") ? run.suite : "rsim-" + run.suite;
}

fs::path ShardDir(const ShardedRun& run, int k) { return run.out / ("shard-" + std::to_string(k)); }

std::string ShardCommand(const ShardedRun& run, const std::string& shard_index) {
  std::ostringstream s;
  s << run.rsim.string() << " eval --skill " << Word(run.skill) << " --suite " << Word(run.suite)
    << " --shard " << shard_index << "/" << run.shards << " --jobs " << run.jobs;
  if (run.episodes) s << " --episodes " << *run.episodes;
  if (!run.policy.empty()) s << " --policy " << Word(run.policy);
  if (!run.policy_mapping.empty()) s << " --policy-mapping " << Word(run.policy_mapping);
  if (run.renderer != "auto") s << " --renderer " << Word(run.renderer);
  s << " --out " << run.out.string() << "/shard-" << shard_index;
  return s.str();
}

std::string SlurmArrayScript(const ShardedRun& run) {
  std::ostringstream s;
  s << "#!/bin/bash\n"
    << "# Written by rsim submit slurm: " << run.shards << " shards of suite " << run.suite
    << " for skill " << run.skill << ",\n"
    << "# task K running rsim eval --shard K/" << run.shards << " into " << run.out.string()
    << "/shard-K.\n"
    << "#SBATCH --job-name=" << JobName(run) << "\n"
    << "#SBATCH --array=0-" << run.shards - 1 << "\n"
    << "#SBATCH --cpus-per-task=" << run.jobs << "\n"
    << "#SBATCH --output=" << run.out.string() << "/shard-%a/slurm.out\n"
    << "#SBATCH --open-mode=append\n"
    << "#SBATCH --requeue\n"
    << "#SBATCH --chdir=" << run.root.string() << "\n";
  if (!run.partition.empty()) s << "#SBATCH --partition=" << run.partition << "\n";
  if (!run.time_limit.empty()) s << "#SBATCH --time=" << run.time_limit << "\n";
  s << "set -euo pipefail\n"
    << "export RSIM_ROOT=" << run.root.string() << "\n"
    << ShardBody(run, "$SLURM_ARRAY_TASK_ID", "$((${SLURM_RESTART_COUNT:-0} + 1))");
  return s.str();
}

std::string SlurmMergeScript(const ShardedRun& run) {
  std::ostringstream s;
  s << "#!/bin/bash\n"
    << "# Written by rsim submit slurm: after every task of the array (afterany), the "
    << run.shards << " shards\n"
    << "# merged into " << run.out.string() << "/merged.json; a shard that did not finish fails "
    << "this job, named.\n"
    << "#SBATCH --job-name=" << JobName(run) << "-merge\n"
    << "#SBATCH --cpus-per-task=1\n"
    << "#SBATCH --output=" << run.out.string() << "/merge.out\n"
    << "#SBATCH --open-mode=append\n"
    << "#SBATCH --chdir=" << run.root.string() << "\n";
  if (!run.partition.empty()) s << "#SBATCH --partition=" << run.partition << "\n";
  s << "set -euo pipefail\n"
    << "export RSIM_ROOT=" << run.root.string() << "\n"
    << "shards=()\n"
    << "for k in $(seq 0 " << run.shards - 1 << "); do shards+=(" << run.out.string()
    << "/shard-$k); done\n"
    << "exec " << run.rsim.string() << " merge --out " << run.out.string() << "/merged.json";
  if (run.gate || run.record) s << " --skill " << Word(run.skill);
  if (run.gate) s << " --gate";
  if (run.record) s << " --record";
  s << " \"${shards[@]}\"\n";
  return s.str();
}

std::string SlurmNightlyReportScript(const fs::path& rsim, const fs::path& root,
                                     const fs::path& out, const std::string& partition, int cpus,
                                     const std::vector<std::string>& flags) {
  std::ostringstream s;
  s << "#!/bin/bash\n"
    << "# Written by rsim nightly --slurm: tonight's pages from every suite's merged result, "
       "after\n"
    << "# every merge job (afterany); a suite whose merge failed is tonight's \"could not run\".\n"
    << "#SBATCH --job-name=rsim-nightly-report\n"
    << "#SBATCH --cpus-per-task=" << cpus << "\n"
    << "#SBATCH --output=" << out.string() << "/report.out\n"
    << "#SBATCH --open-mode=append\n"
    << "#SBATCH --chdir=" << root.string() << "\n";
  if (!partition.empty()) s << "#SBATCH --partition=" << partition << "\n";
  s << "set -euo pipefail\n"
    << "export RSIM_ROOT=" << root.string() << "\n"
    << "exec " << rsim.string() << " nightly --from-merged --out " << out.string();
  for (const std::string& flag : flags) s << " " << Word(flag);
  s << "\n";
  return s.str();
}

std::string KubernetesIndexedJob(const ShardedRun& run, const std::string& image,
                                 const std::string& claim) {
  // Kubernetes names are RFC 1123 labels: lower case, '-' for rsim's '_'.
  std::string name = JobName(run);
  std::transform(name.begin(), name.end(), name.begin(), [](char c) {
    return c == '_' ? '-' : static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  });
  std::ostringstream body;
  body << ShardBody(run, "$JOB_COMPLETION_INDEX", "");
  std::ostringstream s;
  s << "# Written by rsim submit k8s: " << run.shards << " shards of suite " << run.suite
    << " for skill " << run.skill << ".\n"
    << "# When every index has succeeded: " << run.rsim.string() << " merge --out "
    << run.out.string() << "/merged.json " << run.out.string() << "/shard-*\n"
    << "apiVersion: batch/v1\n"
    << "kind: Job\n"
    << "metadata: {name: " << name << "}\n"
    << "spec:\n"
    << "  completions: " << run.shards << "\n"
    << "  parallelism: " << run.shards << "\n"
    << "  completionMode: Indexed\n"
    << "  backoffLimit: " << 2 * run.shards << "  # retried pods resume from their journal\n"
    << "  template:\n"
    << "    spec:\n"
    << "      restartPolicy: Never\n"
    << "      containers:\n"
    << "        - name: rsim\n"
    << "          image: " << image << "  # rsim built at " << run.root.string()
    << " (scripts/setup.sh --no-run)\n"
    << "          workingDir: " << run.root.string() << "\n"
    << "          env: [{name: RSIM_ROOT, value: " << run.root.string() << "}]\n"
    << "          resources: {requests: {cpu: \"" << run.jobs << "\"}}\n"
    << "          command:\n"
    << "            - bash\n"
    << "            - -c\n"
    << "            - |\n";
  std::istringstream lines(body.str());
  for (std::string line; std::getline(lines, line);) s << "              " << line << "\n";
  s << "          volumeMounts: [{name: results, mountPath: /results}]\n"
    << "      volumes: [{name: results, persistentVolumeClaim: {claimName: " << claim << "}}]\n";
  return s.str();
}

}  // namespace rsim::eval
