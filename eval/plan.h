#pragma once

// Step 1 of `rsim eval` (plan → execute → report): what a run is. The suite, the shard, the
// episodes, the sessions, where the run writes and what identifies it for a resume, all
// decided and checked before any episode starts; every refusal is an InputError naming the
// flag or file, the value and the rule.

#include <atomic>
#include <cstddef>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "eval/results.h"
#include "eval/session.h"
#include "eval/workspace.h"
#include "manifest/suite.h"

namespace rsim::eval {

struct Shard {
  int index = 0;  // K, from 0
  int count = 1;  // N; episode i belongs to shard i mod N
};

// K/N from "--shard K/N", else from Slurm (SLURM_ARRAY_TASK_ID - SLURM_ARRAY_TASK_MIN of
// SLURM_ARRAY_TASK_COUNT), else Kubernetes (JOB_COMPLETION_INDEX of RSIM_SHARD_COUNT), else
// 0/1. Throws rsim::InputError on a malformed or out-of-range value.
Shard ResolveShard(const std::string& flag);

struct EvalOptions {
  std::string skill;
  std::string suite;
  int jobs = 1;
  std::optional<int> episodes;  // fewer than the suite's: a smoke run (never recorded)
  std::string policy;           // override: never recorded
  std::string policy_mapping;   // a served policy's observation mapping (--policy-mapping)
  std::string out;              // default: results/runs/<suite>__<skill>__<utc>
  bool record = false;
  std::string shard;  // "K/N"
  std::string renderer = "auto";
  bool progress_bar = true;    // a bar with ETA when stderr is a terminal
  std::string progress_label;  // prefixes each progress line (a nightly's skill / suite)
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

// One episode of the run: a task of the suite (its index in suite.tasks) and the episode index
// within that task (seed = base_seed + index).
struct EpisodeItem {
  std::size_t task = 0;
  int index = 0;
};

// The episodes of `shard`, task by task, episode index ascending: the order every report uses.
std::vector<EpisodeItem> ShardItems(std::size_t task_count, int episodes, Shard shard);

// Journaled episodes placed onto `items`: records[k] holds item k's record when it was
// journaled, and `pending` lists the other items in order. Throws rsim::InputError naming
// `journal_file` and the episode when a record is not one of the items or repeats one.
struct JournalMatch {
  std::vector<std::optional<EpisodeRecord>> records;
  std::vector<std::size_t> pending;
};
JournalMatch MatchJournal(const std::vector<std::string>& tasks,
                          const std::vector<EpisodeItem>& items,
                          std::vector<EpisodeRecord> journaled,
                          const std::filesystem::path& journal_file);

struct EvalPlan {
  manifest::Suite suite;
  std::filesystem::path suite_file;
  Shard shard;
  int episodes = 0;            // per task
  bool full_protocol = false;  // all of the suite's episodes (a shard is still one part)
  std::vector<std::unique_ptr<Session>> sessions;  // one per task, shared by the workers
  std::vector<EpisodeItem> items;
  std::filesystem::path out_dir;
  // What decides the results, hashed and listed: a resume must continue the same run.
  nlohmann::json identity;
  nlohmann::json scene_sha256;
  std::string suite_sha256;
  std::string policy_weights_sha256;
  nlohmann::json render;   // the size rendered: the suite's unless the skill's model fixes it
  nlohmann::json latency;  // LatencyToJson of the limits applied

  const Session& first() const { return *sessions.front(); }
  // The skill's manifest name, or null when the run has no skill (--embodiment runs).
  nlohmann::json skill_name() const;
  // The policy the suite ran: the one name its sessions share, or "scripted" when each task ran
  // its own expert (--policy scripted, or a skill whose policy is the experts).
  std::string policy_name() const;
};

// Loads and checks the suite, the shard, the episode count, the workers and --record's rules,
// and opens one Session per task. Throws rsim::InputError (unknown suite with the valid ids, a
// bad flag, a --record that is not a full-protocol run of the skill's own policy or whose
// destination leaves the skill folder), MismatchError, PolicyUnavailable, rsim::Error (I/O).
EvalPlan PlanEvaluation(const Workspace& ws, const EvalOptions& options);

}  // namespace rsim::eval
