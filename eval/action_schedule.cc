#include "eval/action_schedule.h"

#include <algorithm>
#include <cmath>

namespace rsim::eval {

ActionSchedule::ActionSchedule(const ChunkExecution& chunks) : chunks_(chunks) {
  if (chunks_.temporal_ensemble_coefficient) {
    const int keep = std::max(1, chunks_.chunk_size);
    history_.resize(keep);
    history_start_.assign(keep, 0);
  }
}

void ActionSchedule::Reset() {
  chunk_.rows = 0;
  chunk_row_ = 0;
  chunk_executed_ = 0;
  history_next_ = 0;
  history_count_ = 0;
}

bool ActionSchedule::Next(std::vector<double>& action) {
  if (chunks_.temporal_ensemble_coefficient) return false;  // ask every step
  const int limit = chunks_.n_action_steps > 0 ? chunks_.n_action_steps : chunk_.rows;
  if (chunk_row_ >= chunk_.rows || chunk_executed_ >= limit) return false;
  const auto row = chunk_.Row(chunk_row_++);
  ++chunk_executed_;
  std::copy(row.begin(), row.end(), action.begin());
  return true;
}

void ActionSchedule::Accept(int step, std::vector<double>& action) {
  if (!chunks_.temporal_ensemble_coefficient) {
    chunk_row_ = 0;
    chunk_executed_ = 0;
    Next(action);
    return;
  }
  std::swap(history_[history_next_], chunk_);
  history_start_[history_next_] = step;
  const int slots = static_cast<int>(history_.size());
  history_next_ = (history_next_ + 1) % slots;
  history_count_ = std::min<int>(history_count_ + 1, slots);
  // Average every stored chunk's prediction for this step, oldest first.
  std::fill(action.begin(), action.end(), 0.0);
  double weight_sum = 0;
  int i = 0;
  for (int k = history_count_; k >= 1; --k) {
    const int slot = (history_next_ - k + slots) % slots;
    const int row = step - history_start_[slot];
    if (row < 0 || row >= history_[slot].rows) continue;
    const double w = std::exp(-*chunks_.temporal_ensemble_coefficient * i++);
    const auto values = history_[slot].Row(row);
    for (std::size_t j = 0; j < action.size(); ++j) action[j] += w * values[j];
    weight_sum += w;
  }
  for (double& v : action) v /= weight_sum;
}

}  // namespace rsim::eval
