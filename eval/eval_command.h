#pragma once

// `rsim eval`: a benchmark suite over N worker threads, results identical for any N, in three
// steps: plan (eval/plan.h), execute (eval/execute.h), report (eval/report.h), then write-back.

#include <ostream>

#include <nlohmann/json.hpp>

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
// results, kExitMismatch, kExitBadInput (the skill's policy cannot run), else kExitOk.
int EvalCommand(const Workspace& ws, const EvalOptions& options, std::ostream& out,
                std::ostream& err);

}  // namespace rsim::eval
