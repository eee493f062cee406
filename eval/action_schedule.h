#pragma once

// How a policy's chunks become one action per control step: the queued chunk's rows, n at a time,
// or ACT's temporal ensemble of every stored chunk's prediction for the step. The rollout loop
// and `rsim policy replay` share it, so that a replayed observation sequence gets the actions an
// episode would have applied.

#include <optional>
#include <vector>

#include "policies/policy.h"

namespace rsim::eval {

// How chunks become per-step actions.
struct ChunkExecution {
  // Execute this many rows of each chunk before asking again (0: every row of the chunk).
  int n_action_steps = 0;
  // ACT temporal ensembling: ask every step and average, for the current step, every earlier
  // chunk's prediction with weights exp(-coefficient * i), i = 0 for the oldest. Off when unset.
  std::optional<double> temporal_ensemble_coefficient;
  int chunk_size = 1;  // the policy's chunk length (ensembling keeps that many chunks)
};

class ActionSchedule {
 public:
  explicit ActionSchedule(const ChunkExecution& chunks);

  // Forgets every chunk: the next step asks the policy.
  void Reset();
  // The action for this step from the queued chunk; false when the policy must be asked first
  // (always, with temporal ensembling).
  bool Next(std::vector<double>& action);
  // Where the policy writes its next chunk.
  policies::ActionChunk& chunk() { return chunk_; }
  // After the policy filled chunk() at `step`: `action` = its first row (the queue restarts), or
  // the ensemble for `step` of every stored chunk. The caller has checked the chunk's shape.
  void Accept(int step, std::vector<double>& action);

 private:
  ChunkExecution chunks_;
  policies::ActionChunk chunk_;
  int chunk_row_ = 0;       // next row of chunk_ to execute
  int chunk_executed_ = 0;  // rows executed from chunk_
  // Temporal ensembling: the chunks of the last chunk_size calls, with the step they start at.
  std::vector<policies::ActionChunk> history_;
  std::vector<int> history_start_;
  int history_next_ = 0;
  int history_count_ = 0;
};

}  // namespace rsim::eval
