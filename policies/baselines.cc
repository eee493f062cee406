#include "policies/baselines.h"

#include <algorithm>
#include <optional>
#include <string>
#include <vector>

#include "core/error.h"
#include "sim/scene_task.h"

namespace rsim::policies {
namespace {

class ZeroPolicy : public Policy {
 public:
  explicit ZeroPolicy(const PolicyContext& context)
      : dim_(static_cast<int>(context.actions.dim())) {}
  void Reset(std::uint64_t /*seed*/) override {}
  void Act(const Observation& /*observation*/, ActionChunk& chunk) override {
    chunk.Resize(1, dim_);
    std::fill(chunk.values.begin(), chunk.values.end(), 0.0);
  }

 private:
  int dim_;
};

class HoldPolicy : public Policy {
 public:
  explicit HoldPolicy(const PolicyContext& context)
      : dim_(static_cast<int>(context.actions.dim())) {}
  void Reset(std::uint64_t /*seed*/) override { hold_.clear(); }
  void Act(const Observation& observation, ActionChunk& chunk) override {
    if (hold_.empty()) {
      if (observation.state.size() != static_cast<std::size_t>(dim_)) {
        throw Error("hold: the observation state has " + std::to_string(observation.state.size()) +
                    " values; expected one per action DoF (" + std::to_string(dim_) + ")");
      }
      hold_.assign(observation.state.begin(), observation.state.end());
    }
    chunk.Resize(1, dim_);
    std::copy(hold_.begin(), hold_.end(), chunk.values.begin());
  }

 private:
  int dim_;
  std::vector<double> hold_;  // the state at the episode's first step
};

class RandomPolicy : public Policy {
 public:
  explicit RandomPolicy(const PolicyContext& context) {
    const sim::ActionMap& actions = context.actions;
    for (std::size_t i = 0; i < actions.dim(); ++i) {
      const sim::DofMap& dof = actions.dofs()[i];
      if (dof.ctrl_limited) {
        const double a = actions.ToAction(i, dof.ctrl_min);
        const double b = actions.ToAction(i, dof.ctrl_max);
        ranges_.emplace_back(std::min(a, b), std::max(a, b));
      } else {
        ranges_.emplace_back(-1.0, 1.0);
      }
    }
  }
  void Reset(std::uint64_t seed) override { random_.emplace(seed); }
  void Act(const Observation& /*observation*/, ActionChunk& chunk) override {
    if (!random_) random_.emplace(0);
    chunk.Resize(1, static_cast<int>(ranges_.size()));
    for (std::size_t i = 0; i < ranges_.size(); ++i) {
      chunk.values[i] = random_->In(ranges_[i].first, ranges_[i].second);
    }
  }

 private:
  std::vector<std::pair<double, double>> ranges_;  // action units
  std::optional<sim::SeededUniform> random_;
};

}  // namespace

std::unique_ptr<Policy> CreateZeroPolicy(const PolicyContext& context) {
  return std::make_unique<ZeroPolicy>(context);
}

std::unique_ptr<Policy> CreateHoldPolicy(const PolicyContext& context) {
  return std::make_unique<HoldPolicy>(context);
}

std::unique_ptr<Policy> CreateRandomPolicy(const PolicyContext& context) {
  return std::make_unique<RandomPolicy>(context);
}

}  // namespace rsim::policies
