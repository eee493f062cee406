#pragma once

// One episode: reset the task from the seed, then per control step render the required cameras,
// read the state, ask the policy (or its queued chunk), validate the action, write ctrl for the
// bound groups, step the physics, score. Nothing throws inside the loop: a fault ends the episode
// with an outcome and the evaluation goes on.

#include <atomic>
#include <chrono>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <mujoco/mujoco.h>
#include <nlohmann/json.hpp>

#include "core/digest.h"
#include "eval/action_schedule.h"
#include "policies/policy.h"
#include "sim/action_map.h"
#include "sim/mujoco_ptr.h"
#include "sim/task.h"

namespace rsim::eval {

// policy_timeout: one policy call took longer than the hard limit (LatencyLimits).
enum class Outcome {
  kCompleted,
  kDiverged,
  kPolicyError,
  kActionInvalid,
  kSimError,
  kPolicyTimeout
};
// Every outcome, in declaration order (the order reports list them in).
inline constexpr Outcome kAllOutcomes[] = {Outcome::kCompleted,   Outcome::kDiverged,
                                           Outcome::kPolicyError, Outcome::kActionInvalid,
                                           Outcome::kSimError,    Outcome::kPolicyTimeout};
std::string_view OutcomeName(Outcome outcome);

struct StepTimings {
  double physics_ms = 0;
  double render_ms = 0;
  double policy_ms = 0;
};

struct EpisodeResult {
  std::uint64_t seed = 0;
  Outcome outcome = Outcome::kCompleted;
  bool success = false;         // reward reached the task's maximum at any step
  bool success_at_end = false;  // ... at the last step
  double max_reward = 0;
  double sum_reward = 0;
  int steps = 0;
  int policy_calls = 0;
  std::int64_t clamped_values = 0;  // action values outside ctrlrange, clamped before applying
  int budget_violations = 0;        // policy calls over the latency budget x violation_factor
  bool interrupted = false;         // stopped by RolloutConfig::stop: not a finished episode
  std::string detail;               // why the episode ended early, if it did
  nlohmann::json reset_draws;       // what the reset drew (sim::Task::ResetDraws), or null
  // FNV-1a 64 over the bytes of every step's reward and ctrl, then the final qpos and qvel: two
  // runs with equal digests took the same trajectory to the bit (what replay checks compare).
  std::uint64_t digest = 0;
  StepTimings total;                   // summed over the episode
  std::vector<double> policy_call_ms;  // one entry per policy call
};

// Renders the cameras a policy observes; the runner calls it once per control step.
class FrameSource {
 public:
  virtual ~FrameSource() = default;
  // Renders every required camera of `data` into the images it owns; returns false (with a
  // reason) on a render fault such as a constant frame.
  virtual bool Render(const mjData& data, std::string* error) = 0;
  virtual std::span<const policies::ImageView> images() const = 0;
};

// Receives every control step (videos, trajectories, tests). May be null.
class StepObserver {
 public:
  virtual ~StepObserver() = default;
  virtual void OnReset(const mjData& data) = 0;
  // The cameras the policy observes at `step`, right after they are rendered.
  virtual void OnObserved(int /*step*/, std::span<const policies::ImageView> /*images*/) {}
  virtual void OnStep(int step, const mjData& data, double reward) = 0;
};

// Time limits of one policy call, from the manifest's latency_budget. A call slower than
// budget x violation_factor is counted (EpisodeResult::budget_violations); a call slower than the
// hard limit ends the episode as policy_timeout. An episode's first call is held to warmup_ms
// instead of the budget when the manifest gives one (models warm up: caches, lazy allocation).
struct LatencyLimits {
  double budget_ms = 0;  // per_chunk_ms; 0: no budget, nothing counted, only the floor applies
  std::optional<double> warmup_ms;
  double violation_factor = 2.0;
  double hard_factor = 10.0;
  // The hard limit never goes below this: a fast policy's budget x 10 is a few ms, which a
  // scheduler hiccup on a loaded 2-core CI machine can exceed without any fault in the policy.
  double hard_floor_ms = 1000.0;

  double BudgetMs(bool first_call) const {
    return first_call && warmup_ms ? *warmup_ms : budget_ms;
  }
  // A call slower than this is a violation (infinite without a budget).
  double ViolationMs(bool first_call) const;
  // max(budget x hard_factor, hard_floor_ms).
  double HardLimitMs(bool first_call) const;
};

// Where a runner announces its policy call in flight, for a watchdog on another thread: the
// steady-clock time (ns) by which the call must have returned, 0 while none is in flight.
struct CallWatch {
  std::atomic<std::int64_t> deadline_ns{0};
  std::atomic<std::int64_t> started_ns{0};
  std::atomic<long> tag{-1};  // what the caller runs (e.g. its work item), for the message
};

// Steady-clock nanoseconds, the clock of CallWatch.
std::int64_t SteadyNowNs();

struct RolloutConfig {
  int max_steps = 0;
  int substeps = 1;
  ChunkExecution chunks;
  LatencyLimits latency;
  // Checked every control step: when set, the episode stops and comes back `interrupted`.
  const std::atomic<bool>* stop = nullptr;
  CallWatch* watch = nullptr;  // announced policy calls (may be null)
};

class EpisodeRunner {
 public:
  // `model`, `task`, `actions`, `policy` and `frames` must outlive the runner. `frames` may be
  // null (physics-only episodes). A task that writes its model at reset gets the runner's own
  // copy of `model` (Task::WritesModelAtReset); `frames` may still draw with `model`, because
  // the renderer takes every pose from the mjData. Throws rsim::Error when the copy fails.
  EpisodeRunner(const mjModel& model, const sim::Task& task, const sim::ActionMap& actions,
                policies::Policy& policy, FrameSource* frames, RolloutConfig config);

  // Runs one episode. Never throws for faults inside the episode (policy exceptions, NaN
  // actions, calls over the hard limit, MuJoCo errors, divergence): they become the outcome.
  EpisodeResult Run(std::uint64_t seed, StepObserver* observer = nullptr);

  const mjData& data() const { return *data_; }
  // Hooks set after construction by whoever owns the runner (see RolloutConfig).
  void set_stop(const std::atomic<bool>* stop) { config_.stop = stop; }
  void set_watch(CallWatch* watch) { config_.watch = watch; }

 private:
  // Run's step loop; every step's reward and ctrl go into `digest`.
  EpisodeResult RunSteps(std::uint64_t seed, StepObserver* observer, Fnv1a64& digest);
  // The loop's steps. Each returns false after writing the outcome and detail into `result`.
  bool ResetTask(std::uint64_t seed, EpisodeResult& result);
  bool CallPolicy(int step, std::span<const policies::ImageView> images, EpisodeResult& result);
  // A step between calls, for a policy that observes every step (Policy::ObservesEveryStep).
  bool ObservePolicy(int step, std::span<const policies::ImageView> images, EpisodeResult& result);
  bool StepPhysics(int step, EpisodeResult& result);

  sim::ModelPtr own_model_;  // set for a task that writes its model at reset
  const mjModel& model_;     // *own_model_ when set, else the caller's
  const sim::Task& task_;
  const sim::ActionMap& actions_;
  policies::Policy& policy_;
  FrameSource* frames_;
  RolloutConfig config_;
  sim::DataPtr data_;
  std::vector<double> state_;
  std::vector<double> action_;
  ActionSchedule schedule_;
};

// 95 % Wilson score interval for k successes in n trials.
struct Interval {
  double low = 0, high = 0;
};
Interval WilsonInterval(int successes, int trials, double z = 1.96);

}  // namespace rsim::eval
