#pragma once

// Step 2 of `rsim eval` (plan → execute → report): the planned episodes over worker threads,
// each finished episode journaled before it is reported, a watchdog beside the policy calls.
// Results do not depend on the number of workers: an episode depends only on its seed.

#include <atomic>
#include <cstddef>
#include <functional>
#include <memory>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "eval/journal.h"
#include "eval/plan.h"
#include "eval/results.h"

namespace rsim::eval {

// What one worker thread runs: its own simulator state, renderer and policy.
class EpisodeWorker {
 public:
  virtual ~EpisodeWorker() = default;
  // Runs work item `item`. A result with `interrupted` set is not finished: it is dropped.
  virtual EpisodeRecord Run(std::size_t item) = 0;
};

struct ExecuteOptions {
  int jobs = 1;
  const std::atomic<bool>* interrupt = nullptr;  // when set, nothing more starts
};

// Runs items 0..count-1, each at most once, over min(jobs, count) threads (worker 0 on the
// caller's thread); worker j is made by make_worker(j) on its own thread, lazily, before its
// first item. on_done(item, record) runs on the worker's thread for every finished episode and
// must be thread-safe. Returns the wall time in seconds. If a worker (or on_done) throws, the
// others finish the episode they are in and start no more; then this throws rsim::Error
// "evaluation worker failed: <what>".
double ExecuteEpisodes(std::size_t count, const ExecuteOptions& options,
                       const std::function<std::unique_ptr<EpisodeWorker>(int)>& make_worker,
                       const std::function<void(std::size_t, EpisodeRecord)>& on_done);

// A plan's episodes, executed.
struct Execution {
  std::vector<std::optional<EpisodeRecord>> records;  // by plan item; empty: not finished
  std::size_t resumed = 0;                            // items taken from the journal
  int jobs = 1;                                       // workers used
  double wall_s = 0;
  // GL_RENDERER and GL_VERSION (which names Mesa's version) of the first worker's context.
  std::string gl_renderer = "none (no camera rendered)";
  std::string gl_version = "none (no camera rendered)";

  // The finished episodes in plan order.
  std::vector<EpisodeRecord> Finished() const;
  bool partial() const;
};

// Starts (or, with options.resume, continues) the plan's journal, then runs every pending item
// with `options.jobs` workers, journaling each finished episode and reporting it to stderr.
// A policy call that outlives its hard limit by options.watchdog_margin_ms ends the process
// with kExitWatchdog after the journal is flushed, naming the episode and the resume command.
// Throws rsim::InputError (a resume of another run's journal), rsim::Error (I/O, a worker).
Execution ExecutePlan(const EvalPlan& plan, const EvalOptions& options, std::ostream& out,
                      std::ostream& err);

}  // namespace rsim::eval
