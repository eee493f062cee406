#pragma once

// A suite sharded over a scheduler (`rsim submit`): the batch scripts of a Slurm job array and
// its merge job, and the Kubernetes Indexed Job, all written from one description so that what
// the docs show is what the command submits. Pure text: nothing here runs or touches a file.
//
// The shape on Slurm: an array of N tasks, task K running `rsim eval --shard K/N` into
// OUT/shard-K (its log OUT/shard-K/slurm.out, appended across attempts), each requeueable: a
// task that is requeued (node failure, preemption, `scontrol requeue`) continues from its
// journal (`--resume`), so the merged result is unchanged. Then one merge job, submitted with
// `--dependency=afterany:<array>` (afterok would leave it pending forever after a failed shard):
// `rsim merge` of the N shard folders, which fails naming a shard that did not finish.

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace rsim::eval {

struct ShardedRun {
  std::string skill;  // as `rsim eval --skill` takes it
  std::string suite;
  int shards = 1;
  int jobs = 1;  // worker threads per shard; each array task asks for this many CPUs
  std::optional<int> episodes;
  std::string policy;          // a candidate in place of the skill's own; empty: its own
  std::string policy_mapping;  // a served policy's observation mapping
  std::string renderer = "auto";
  std::string partition;   // empty: the cluster's default partition
  std::string time_limit;  // per shard task, Slurm's format (e.g. 30:00); empty: the partition's
  bool gate = false;       // the merge job gates the merged result against the skill's record
  bool record = false;     // ... and records it when it passes (or when not gated)
  // Absolute paths as the jobs see them (a shared file system on a real cluster); #SBATCH lines
  // cannot quote, so none may hold whitespace, quotes or '%' (CheckBatchPath).
  std::filesystem::path out;   // shard folders, logs, the merged result
  std::filesystem::path rsim;  // the binary the jobs run
  std::filesystem::path root;  // the workspace: the jobs' working folder and RSIM_ROOT
};

// Throws rsim::InputError naming `flag` when `path` is relative or holds a character a batch
// script's directive lines cannot carry (whitespace, quotes, '%', '\\', '$').
void CheckBatchPath(const std::string& flag, const std::filesystem::path& path);

// The jobs' name in squeue: the suite id, prefixed "rsim-" unless it starts with "rsim".
std::string JobName(const ShardedRun& run);

// The folder of shard `k`, as the scripts name it: OUT/shard-K.
std::filesystem::path ShardDir(const ShardedRun& run, int k);

// The `rsim eval` command of one shard, with `shard_index` as given (a number or a shell
// variable reference such as "$SLURM_ARRAY_TASK_ID"), its --out the shard's folder.
std::string ShardCommand(const ShardedRun& run, const std::string& shard_index);

// The Slurm array's batch script (submit with `sbatch --parsable`).
std::string SlurmArrayScript(const ShardedRun& run);

// The merge job's batch script (submit with `sbatch --parsable
// --dependency=afterany:<array job id>`): rsim merge of the N shard folders into
// OUT/merged.json, then, as asked, the gate and --record (rsim merge --gate --record).
std::string SlurmMergeScript(const ShardedRun& run);

// The job a Slurm nightly (`rsim nightly --slurm`) runs after every merge job (afterany): `rsim
// nightly --from-merged --out OUT` with `flags` (the skills, policy, workers, videos), writing
// tonight's pages from OUT/<skill>/<suite>/merged.json. `partition` empty: the cluster's default.
std::string SlurmNightlyReportScript(const std::filesystem::path& rsim,
                                     const std::filesystem::path& root,
                                     const std::filesystem::path& out, const std::string& partition,
                                     int cpus, const std::vector<std::string>& flags);

// A Kubernetes Indexed Job of the N shards: `image` holds rsim's checkout at `root` (built with
// scripts/setup.sh --no-run), `claim` is the PersistentVolumeClaim mounted at /results, where
// OUT lives. A pod that is retried continues from its shard's journal, as on Slurm.
std::string KubernetesIndexedJob(const ShardedRun& run, const std::string& image,
                                 const std::string& claim);

}  // namespace rsim::eval
