#pragma once

// `rsim eval`: a benchmark suite over N worker threads, results identical for any N.

#include <atomic>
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
  // Continue the run journaled in `out` (OUT/journal.jsonl): its finished episodes are not run
  // again, and the result equals an uninterrupted run's (timings aside).
  bool resume = false;
  // When set (SIGINT), episodes in flight stop, nothing more starts, and the result has
  // "partial": true; a partial run is never recorded.
  const std::atomic<bool>* interrupt = nullptr;
  // A policy call still running this long after its hard limit ends the process with
  // kExitWatchdog (eval/watchdog.h), the journal flushed. 0: no watchdog.
  int watchdog_margin_ms = 2000;  // kWatchdogMarginMs
};

// Runs the suite; returns the results JSON (also written to out/result.json), journaling each
// finished episode in out/journal.jsonl. With --record, writes rskills/<skill>/eval/<suite>.json,
// then the manifest's benchmarks block, each atomically (RecordResult). Throws InputError (bad
// input, --record of a run that is not full protocol, a --resume of another run's journal),
// MismatchError, PolicyUnavailable, rsim::Error (I/O). A policy call that never returns ends the
// process (see watchdog_margin_ms).
nlohmann::json RunEvaluation(const Workspace& ws, const EvalOptions& options, std::ostream& out,
                             std::ostream& err);

// RunEvaluation with SIGINT handled: returns kExitInterrupted (130) after writing the partial
// results, kExitMismatch, kExitBadInput (the skill's policy cannot run), else kExitOk.
int EvalCommand(const Workspace& ws, const EvalOptions& options, std::ostream& out,
                std::ostream& err);

// `rsim merge OUT IN...`: shard results of one suite run into exactly the single run's result.
nlohmann::json MergeShards(const std::vector<nlohmann::json>& shards);

}  // namespace rsim::eval
