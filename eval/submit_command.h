#pragma once

// `rsim submit slurm|k8s`: a suite sharded over a scheduler (eval/batch_jobs.h): Slurm's job
// array with its merge job, submitted with sbatch; Kubernetes' Indexed Job, printed.

#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "eval/batch_jobs.h"
#include "eval/cli_forward.h"
#include "eval/workspace.h"

namespace rsim::eval {

struct SubmitOptions {
  std::string scheduler;  // "slurm" or "k8s"
  std::string skill;
  std::string suite;
  int shards = 0;
  int jobs = 1;
  std::optional<int> episodes;
  std::string policy;
  std::string policy_mapping;
  std::string renderer = "auto";
  std::string partition;
  std::string time_limit;
  std::string out;  // default: results/runs/<suite>__<skill>__<utc> (k8s: under /results)
  bool gate = false;
  bool record = false;
  bool dry_run = false;
  std::string image = "your-registry/rsim:latest";  // k8s
  std::string image_root = "/opt/rsim";             // k8s: the checkout inside the image
  std::string claim = "rsim-results";               // k8s
  std::string command_line;
};

// The submission checked before anything is written or submitted: the skill, suite, policy and
// flags as `rsim eval` checks them (one shard is planned), no more shards than episodes, --record
// only for a full-protocol run of the skill's own policy, --gate only with a record to gate
// against, paths a batch script can carry. Returns the run the scripts describe. Throws
// rsim::InputError naming the flag, and what PlanEvaluation throws (MismatchError,
// PolicyUnavailable, rsim::Error).
ShardedRun PlanSubmission(const Workspace& ws, const SubmitOptions& options);

// Runs `argv` (an `sbatch --parsable ...` command) and returns the job id it printed ("ID" or
// "ID;CLUSTER"). Throws rsim::Error with sbatch's own message when it refused.
std::string SubmitBatchScript(const std::vector<std::string>& argv);

// The job ids of a submitted run; empty for a dry run.
struct SubmittedJobs {
  std::string array_job;
  std::string merge_job;
};

// Submits a planned run to Slurm as SubmitCommand describes (or, with options.dry_run, prints
// its scripts), reporting the job ids to `out`. Throws rsim::InputError when OUT holds an
// earlier run, rsim::Error when sbatch is missing or refuses (its message).
SubmittedJobs SubmitSlurm(const ShardedRun& run, const SubmitOptions& options, std::ostream& out);

// `rsim submit`: PlanSubmission, then for slurm: writes OUT/slurm/{array,merge}.sbatch and
// OUT/shard-K/, submits the array with sbatch, then the merge job with
// --dependency=afterany:<array> (the array is cancelled if that fails), and writes
// OUT/slurm/jobs.json with both job ids. --dry-run prints the scripts and the sbatch commands
// instead, writing nothing. k8s: prints the Indexed Job (--dry-run is required: apply it with
// kubectl). Throws rsim::InputError (bad input, as above), rsim::Error (sbatch missing or refusing:
// its message).
int SubmitCommand(const Workspace& ws, const SubmitOptions& options, std::ostream& out,
                  std::ostream& err);

void AddSubmitFlags(CLI::App& command, SubmitOptions& options);

}  // namespace rsim::eval
