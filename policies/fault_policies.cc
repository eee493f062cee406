#include "policies/fault_policies.h"

#include <fcntl.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <limits>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "core/error.h"

#include "sim/scene_task.h"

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

// Parses the unsigned integer in environment variable `name`; nullopt when unset or empty.
std::optional<std::uint64_t> EnvUnsigned(const char* name) {
  const char* text = std::getenv(name);
  if (text == nullptr || *text == '\0') return std::nullopt;
  char* end = nullptr;
  const unsigned long long value = std::strtoull(text, &end, 10);
  if (*end != '\0' || *text == '-') {
    throw Error(std::string(name) + ": not a whole number; got '" + text +
                "'; expected digits only, e.g. 25");
  }
  return value;
}

// Holds the first observed state of the episode: the base of the slow and hang faults.
class HoldFirstState : public Policy {
 public:
  explicit HoldFirstState(std::size_t dim) : held_(dim) {}
  void Reset(std::uint64_t) override { held_set_ = false; }
  void Act(const Observation& observation, ActionChunk& chunk) override {
    if (!held_set_) {
      std::copy(observation.state.begin(), observation.state.end(), held_.begin());
      held_set_ = true;
    }
    chunk.Resize(1, static_cast<int>(held_.size()));
    std::copy(held_.begin(), held_.end(), chunk.values.begin());
  }

 private:
  std::vector<double> held_;
  bool held_set_ = false;
};

class SlowPolicy : public HoldFirstState {
 public:
  SlowPolicy(std::size_t dim, std::chrono::milliseconds delay)
      : HoldFirstState(dim), delay_(delay) {}
  void Act(const Observation& observation, ActionChunk& chunk) override {
    std::this_thread::sleep_for(delay_);
    HoldFirstState::Act(observation, chunk);
  }

 private:
  std::chrono::milliseconds delay_;
};

class HangPolicy : public HoldFirstState {
 public:
  HangPolicy(std::size_t dim, std::optional<std::uint64_t> seed, std::string marker)
      : HoldFirstState(dim), seed_(seed), marker_(std::move(marker)) {}
  void Reset(std::uint64_t seed) override {
    HoldFirstState::Reset(seed);
    hang_ = !seed_ || *seed_ == seed;
    if (hang_ && !marker_.empty()) {
      // O_EXCL: exactly one episode, in one process, wins the right to hang.
      const int fd = ::open(marker_.c_str(), O_WRONLY | O_CREAT | O_EXCL, 0644);
      hang_ = fd >= 0;
      if (fd >= 0) ::close(fd);
    }
  }
  void Act(const Observation& observation, ActionChunk& chunk) override {
    while (hang_) std::this_thread::sleep_for(std::chrono::hours(1));
    HoldFirstState::Act(observation, chunk);
  }

 private:
  std::optional<std::uint64_t> seed_;
  std::string marker_;
  bool hang_ = false;
};

class WeakenedExpert : public Policy {
 public:
  WeakenedExpert(std::unique_ptr<Policy> expert, std::size_t dim)
      : expert_(std::move(expert)), frozen_(dim) {}
  void Reset(std::uint64_t seed) override {
    expert_->Reset(seed);
    // A stream of its own, so the sabotage does not depend on the expert's randomness.
    sabotaged_ = sim::SeededUniform(seed ^ 0x5EED5AB07A6Eull).Next() < 0.25;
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

std::unique_ptr<Policy> CreateSlowPolicy(const PolicyContext& context) {
  const std::uint64_t ms = EnvUnsigned("RSIM_FAULT_SLOW_MS").value_or(25);
  return std::make_unique<SlowPolicy>(context.actions.dim(),
                                      std::chrono::milliseconds(static_cast<std::int64_t>(ms)));
}

std::unique_ptr<Policy> CreateHangPolicy(const PolicyContext& context) {
  const char* marker = std::getenv("RSIM_FAULT_HANG_MARKER");
  return std::make_unique<HangPolicy>(context.actions.dim(), EnvUnsigned("RSIM_FAULT_HANG_SEED"),
                                      marker != nullptr ? marker : "");
}

std::unique_ptr<Policy> CreateWeakenedExpert(const PolicyContext& context) {
  if (context.expert == nullptr) {
    throw Error("scripted_weakened: task '" + context.task.name + "' has no scripted expert");
  }
  return std::make_unique<WeakenedExpert>(context.expert(context), context.actions.dim());
}

}  // namespace rsim::policies
