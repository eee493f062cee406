#include "eval/execute.h"

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <map>
#include <mutex>
#include <sstream>
#include <thread>

#include "core/error.h"
#include "eval/cli.h"
#include "eval/progress.h"
#include "eval/session.h"
#include "eval/watchdog.h"

namespace rsim::eval {
namespace {

int WorkersFor(int jobs, std::size_t count) {
  return std::min<int>(jobs, std::max<int>(1, static_cast<int>(count)));
}

// One thread's share of a suite: a Worker (EGL context, renderer, mjData, task, policy) per
// task, made when the thread first meets the task.
class SuiteWorker : public EpisodeWorker {
 public:
  SuiteWorker(const EvalPlan& plan, const std::vector<std::size_t>& pending,
              const std::atomic<bool>* interrupt, CallWatch* watch, Execution* gl_out)
      : plan_(plan), pending_(pending), interrupt_(interrupt), watch_(watch), gl_out_(gl_out) {}

  EpisodeRecord Run(std::size_t p) override {
    const std::size_t k = pending_[p];
    const EpisodeItem& item = plan_.items[k];
    std::unique_ptr<Worker>& w = workers_[item.task];
    if (!w) {
      w = std::make_unique<Worker>(*plan_.sessions[item.task]);
      w->runner().set_stop(interrupt_);
      w->runner().set_watch(watch_);
      if (w->frames() && gl_out_ != nullptr) {
        gl_out_->gl_renderer = w->frames()->context().gl_renderer();
        gl_out_->gl_version = w->frames()->context().gl_version();
      }
    }
    if (watch_ != nullptr) watch_->tag.store(static_cast<long>(k));
    const auto seed = static_cast<std::uint64_t>(plan_.suite.base_seed + item.index);
    return {plan_.suite.tasks[item.task], item.index, w->Run(seed)};
  }

 private:
  const EvalPlan& plan_;
  const std::vector<std::size_t>& pending_;
  const std::atomic<bool>* interrupt_;
  CallWatch* watch_;
  Execution* gl_out_;  // worker 0 only: where the renderer the provenance names goes
  std::map<std::size_t, std::unique_ptr<Worker>> workers_;
};

// The watchdog's last act: the journal complete, the episode named, the way to continue.
// `holder` owns the watchdog; the callback reads its slots through it.
void StartWatchdog(const EvalPlan& plan, const EvalOptions& options, int jobs, Journal& journal,
                   std::ostream& err, std::unique_ptr<Watchdog>& holder) {
  if (options.watchdog_margin_ms <= 0) return;
  std::string resume_hint =
      options.command_line.empty() ? std::string("rsim eval ...") : options.command_line;
  if (!options.resume) resume_hint += " --resume " + plan.out_dir.string();
  const auto fire = [&plan, &options, &journal, &err, &holder, resume_hint](
                        int slot, std::chrono::milliseconds running) {
    journal.Quiesce();
    const long k = holder ? holder->slot(slot)->tag.load() : -1;
    std::ostringstream message;
    message << "rsim eval: watchdog: a policy call has not returned after " << running.count()
            << " ms (hard limit " << plan.first().rollout().latency.HardLimitMs(false)
            << " ms + margin " << options.watchdog_margin_ms << " ms)";
    if (k >= 0 && static_cast<std::size_t>(k) < plan.items.size()) {
      const EpisodeItem& item = plan.items[static_cast<std::size_t>(k)];
      message << " in " << plan.suite.tasks[item.task] << " episode #" << item.index << " (seed "
              << plan.suite.base_seed + item.index << ")";
    }
    message << "; stopping with exit code " << kExitWatchdog << ". The finished episodes are in "
            << journal.file().string() << "; continue with: " << resume_hint << '\n';
    err << message.str() << std::flush;
    std::_Exit(kExitWatchdog);
  };
  holder =
      std::make_unique<Watchdog>(jobs, std::chrono::milliseconds(options.watchdog_margin_ms), fire);
}

}  // namespace

double ExecuteEpisodes(std::size_t count, const ExecuteOptions& options,
                       const std::function<std::unique_ptr<EpisodeWorker>(int)>& make_worker,
                       const std::function<void(std::size_t, EpisodeRecord)>& on_done) {
  std::atomic<std::size_t> next{0};
  std::mutex error_mutex;
  std::string worker_error;
  const auto stopped = [&] {
    return options.interrupt != nullptr && options.interrupt->load(std::memory_order_relaxed);
  };
  const auto start = std::chrono::steady_clock::now();
  auto work = [&](int worker_index) {
    try {
      std::unique_ptr<EpisodeWorker> worker;
      for (std::size_t item; !stopped() && (item = next.fetch_add(1)) < count;) {
        if (!worker) worker = make_worker(worker_index);
        EpisodeRecord record = worker->Run(item);
        if (record.result.interrupted) break;  // not finished: neither journaled nor reported
        on_done(item, std::move(record));
      }
    } catch (const std::exception& e) {
      std::lock_guard<std::mutex> lock(error_mutex);
      if (worker_error.empty()) worker_error = e.what();
      next = count;  // the others start nothing more
    }
  };
  const int jobs = WorkersFor(options.jobs, count);
  std::vector<std::thread> threads;
  for (int j = 1; j < jobs; ++j) threads.emplace_back(work, j);
  work(0);
  for (auto& t : threads) t.join();
  if (!worker_error.empty()) throw Error("evaluation worker failed: " + worker_error);
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

std::vector<EpisodeRecord> Execution::Finished() const {
  std::vector<EpisodeRecord> done;
  for (const auto& r : records) {
    if (r.has_value()) done.push_back(*r);
  }
  return done;
}

bool Execution::partial() const {
  return std::any_of(records.begin(), records.end(), [](const auto& r) { return !r.has_value(); });
}

Execution ExecutePlan(const EvalPlan& plan, const EvalOptions& options, std::ostream& out,
                      std::ostream& err) {
  std::vector<EpisodeRecord> journaled;
  std::unique_ptr<Journal> journal = options.resume
                                         ? Journal::Resume(plan.out_dir, plan.identity, &journaled)
                                         : Journal::Start(plan.out_dir, plan.identity);
  JournalMatch match =
      MatchJournal(plan.suite.tasks, plan.items, std::move(journaled), journal->file());
  Execution run;
  run.records = std::move(match.records);
  run.resumed = plan.items.size() - match.pending.size();
  if (options.resume) {
    out << "resuming " << plan.out_dir.string() << ": " << run.resumed << " of "
        << plan.items.size() << " episodes journaled, " << match.pending.size() << " to run\n";
  }
  run.jobs = WorkersFor(options.jobs, match.pending.size());

  // A call that never returns cannot be cancelled: the watchdog ends the process, after the
  // journal holds every finished episode.
  std::unique_ptr<Watchdog> watchdog;
  StartWatchdog(plan, options, run.jobs, *journal, err, watchdog);
  Progress progress(err, static_cast<int>(match.pending.size()), options.progress_bar,
                    options.progress_label);
  const auto make_worker = [&](int j) -> std::unique_ptr<EpisodeWorker> {
    return std::make_unique<SuiteWorker>(plan, match.pending, options.interrupt,
                                         watchdog ? watchdog->slot(j) : nullptr,
                                         j == 0 ? &run : nullptr);
  };
  const auto on_done = [&](std::size_t p, EpisodeRecord record) {
    journal->Append(record);
    progress.Done(record);
    run.records[match.pending[p]] = std::move(record);  // one item per thread: no race
  };
  run.wall_s =
      ExecuteEpisodes(match.pending.size(), {run.jobs, options.interrupt}, make_worker, on_done);
  watchdog.reset();  // before the journal and the plan it reads go
  return run;
}

}  // namespace rsim::eval
