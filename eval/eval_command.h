#pragma once

// `rsim eval`: a benchmark suite over N worker threads, results identical for any N, in three
// steps: plan (eval/plan.h), execute (eval/execute.h), report (eval/report.h), then write-back.

#include <ostream>

#include <nlohmann/json.hpp>

#include "eval/cli_forward.h"
#include "eval/plan.h"
#include "eval/report.h"
#include "eval/workspace.h"

namespace rsim::eval {

// Runs the suite; returns the results JSON (also written to out/result.json), journaling each
// finished episode in out/journal.jsonl. With --record, writes rskills/<skill>/eval/<suite>.json,
// then the manifest's benchmarks block, each atomically (RecordResult). Throws InputError (bad
// input, --record of a run that is not full protocol, a --resume of another run's journal),
// MismatchError, PolicyUnavailable, rsim::Error (I/O). A policy call that never returns ends the
// process (see EvalOptions::watchdog_margin_ms).
nlohmann::json RunEvaluation(const Workspace& ws, const EvalOptions& options, std::ostream& out,
                             std::ostream& err);

// RunEvaluation with SIGINT handled: returns kExitInterrupted (130) after writing the partial
// results, else kExitOk. Throws as RunEvaluation (RunCli maps the exceptions to exit codes).
int EvalCommand(const Workspace& ws, const EvalOptions& options, std::ostream& out,
                std::ostream& err);

// `rsim eval` as typed: its options, and --resume's optional folder.
struct EvalCliOptions {
  EvalOptions eval;
  std::string resume_dir;
  CLI::Option* resume = nullptr;
  std::string command_line;
};
void AddEvalFlags(CLI::App& command, EvalCliOptions& options);
// EvalCommand with --resume applied; 2 when --resume and --out name different folders.
int RunEvalCli(const Workspace& ws, const EvalCliOptions& options, std::ostream& out,
               std::ostream& err);

// `rsim merge`: shard results (rsim eval --shard K/N), or shard folders holding them, into the
// single run's result; then, as asked, the gate against the skill's record (exit 1 unless it
// passes, nothing recorded) and the write-back. Throws InputError naming every shard that did not
// finish (a folder without its result.json, and its log when it has one) and shards that do not
// belong together (report.h's MergeShards), a --gate without a record, a --record of a run that
// is not full protocol.
struct MergeOptions {
  std::string out;
  std::vector<std::string> inputs;
  std::string skill;  // for --gate and --record
  bool gate = false;
  bool record = false;
};
void AddMergeFlags(CLI::App& command, MergeOptions& options);
int MergeCommand(const Workspace& ws, const MergeOptions& options, std::ostream& out,
                 std::ostream& err);

}  // namespace rsim::eval
