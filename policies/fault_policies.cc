#include "policies/fault_policies.h"

#include <limits>
#include <vector>

#include "sim/tasks/task_util.h"

namespace rsim::policies {
namespace {

class NanPolicy : public Policy {
 public:
  explicit NanPolicy(std::size_t dim) : dim_(static_cast<int>(dim)) {}
  void Reset(std::uint64_t) override {}
  void Act(const Observation&, ActionChunk& chunk) override {
    chunk.Resize(1, dim_);
    std::fill(chunk.values.begin(), chunk.values.end(), std::numeric_limits<double>::quiet_NaN());
  }

 private:
  int dim_;
};

class WeakenedExpert : public Policy {
 public:
  WeakenedExpert(std::unique_ptr<Policy> expert, std::size_t dim)
      : expert_(std::move(expert)), frozen_(dim) {}
  void Reset(std::uint64_t seed) override {
    expert_->Reset(seed);
    // A stream of its own, so the sabotage does not depend on the expert's randomness.
    sabotaged_ = sim::tasks::SeededUniform(seed ^ 0x5EED5AB07A6Eull).Next() < 0.25;
    frozen_set_ = false;
  }
  void Act(const Observation& observation, ActionChunk& chunk) override {
    if (sabotaged_ && observation.step >= kFreezeStep) {
      if (!frozen_set_) {
        std::copy(observation.state.begin(), observation.state.end(), frozen_.begin());
        frozen_set_ = true;
      }
      chunk.Resize(1, static_cast<int>(frozen_.size()));
      std::copy(frozen_.begin(), frozen_.end(), chunk.values.begin());
      return;
    }
    expert_->Act(observation, chunk);
  }

 private:
  static constexpr int kFreezeStep = 60;
  std::unique_ptr<Policy> expert_;
  std::vector<double> frozen_;
  bool sabotaged_ = false;
  bool frozen_set_ = false;
};

}  // namespace

std::unique_ptr<Policy> CreateNanPolicy(const PolicyContext& context) {
  return std::make_unique<NanPolicy>(context.actions.dim());
}

std::unique_ptr<Policy> CreateWeakenedExpert(const PolicyContext& context) {
  return std::make_unique<WeakenedExpert>(FindPolicy("scripted", context.task.name).create(context),
                                          context.actions.dim());
}

}  // namespace rsim::policies
