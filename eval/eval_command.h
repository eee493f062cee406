#pragma once

// `rsim eval`: a benchmark suite over N worker threads, results identical for any N.

#include <optional>
#include <ostream>
#include <string>

#include <nlohmann/json.hpp>

#include "eval/workspace.h"

namespace rsim::eval {

struct Shard {
  int index = 0;  // K, from 0
  int count = 1;  // N; episode i belongs to shard i mod N
};

// K/N from "--shard K/N", else from Slurm (SLURM_ARRAY_TASK_ID - SLURM_ARRAY_TASK_MIN of
// SLURM_ARRAY_TASK_COUNT), else Kubernetes (JOB_COMPLETION_INDEX with --shard-count N... see
// README), else 0/1. Throws rsim::InputError on a malformed value.
Shard ResolveShard(const std::string& flag);

struct EvalOptions {
  std::string skill;
  std::string suite;
  int jobs = 1;
  std::optional<int> episodes;  // fewer than the suite's: a smoke run (never recorded)
  std::string policy;           // override: never recorded
  std::string out;              // default: results/runs/<suite>__<skill>__<utc>
  bool record = false;
  std::string shard;  // "K/N"
  std::string renderer = "auto";
  bool progress_bar = true;  // a bar with ETA when stderr is a terminal
  std::string command_line;
};

// Runs the suite; returns the results JSON (also written to out/result.json). With --record,
// writes rskills/<skill>/eval/<suite>.json, then the manifest's benchmarks block, each
// atomically. Throws InputError (bad input, or --record of a run that is not full protocol),
// MismatchError, PolicyUnavailable.
nlohmann::json RunEvaluation(const Workspace& ws, const EvalOptions& options, std::ostream& out,
                             std::ostream& err);

int EvalCommand(const Workspace& ws, const EvalOptions& options, std::ostream& out,
                std::ostream& err);

// `rsim merge OUT IN...`: shard results of one suite run into exactly the single run's result.
nlohmann::json MergeShards(const std::vector<nlohmann::json>& shards);

}  // namespace rsim::eval
