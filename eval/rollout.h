#pragma once

// One episode: reset the task from the seed, then per control step render the required cameras,
// read the state, ask the policy (or its queued chunk), validate the action, write ctrl for the
// bound groups, step the physics, score. Nothing throws inside the loop: a fault ends the episode
// with an outcome and the evaluation goes on.

#include <chrono>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <mujoco/mujoco.h>

#include "policies/policy.h"
#include "sim/action_map.h"
#include "sim/mujoco_ptr.h"
#include "sim/task.h"

namespace rsim::eval {

enum class Outcome { kCompleted, kDiverged, kPolicyError, kActionInvalid, kSimError };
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
  std::int64_t clamped_values = 0;     // action values outside ctrlrange, clamped before applying
  std::string detail;                  // why the episode ended early, if it did
  StepTimings total;                   // summed over the episode
  std::vector<double> policy_call_ms;  // one entry per policy call
};

// How chunks become per-step actions.
struct ChunkExecution {
  // Execute this many rows of each chunk before asking again (0: every row of the chunk).
  int n_action_steps = 0;
  // ACT temporal ensembling: ask every step and average, for the current step, every earlier
  // chunk's prediction with weights exp(-coefficient * i), i = 0 for the oldest. Off when unset.
  std::optional<double> temporal_ensemble_coefficient;
  int chunk_size = 1;  // the policy's chunk length (ensembling keeps that many chunks)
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

struct RolloutConfig {
  int max_steps = 0;
  int substeps = 1;
  ChunkExecution chunks;
};

class EpisodeRunner {
 public:
  // `model`, `task`, `actions`, `policy` and `frames` must outlive the runner. `frames` may be
  // null (physics-only episodes).
  EpisodeRunner(const mjModel& model, const sim::Task& task, const sim::ActionMap& actions,
                policies::Policy& policy, FrameSource* frames, RolloutConfig config);

  // Runs one episode. Never throws for faults inside the episode (policy exceptions, NaN
  // actions, MuJoCo errors, divergence): they become the outcome.
  EpisodeResult Run(std::uint64_t seed, StepObserver* observer = nullptr);

  const mjData& data() const { return *data_; }

 private:
  // The action to apply at `step`, from the queued chunk or the ensemble; false when the
  // policy must be asked first.
  bool NextAction(int step, std::vector<double>& action);
  void Reset();

  const mjModel& model_;
  const sim::Task& task_;
  const sim::ActionMap& actions_;
  policies::Policy& policy_;
  FrameSource* frames_;
  RolloutConfig config_;
  sim::DataPtr data_;
  std::vector<double> state_;
  std::vector<double> action_;
  policies::ActionChunk chunk_;
  int chunk_row_ = 0;       // next row of chunk_ to execute
  int chunk_executed_ = 0;  // rows executed from chunk_
  // Temporal ensembling: the chunks of the last chunk_size calls, with the step they start at.
  std::vector<policies::ActionChunk> history_;
  std::vector<int> history_start_;
  int history_next_ = 0;
  int history_count_ = 0;
};

// 95 % Wilson score interval for k successes in n trials.
struct Interval {
  double low = 0, high = 0;
};
Interval WilsonInterval(int successes, int trials, double z = 1.96);

}  // namespace rsim::eval
