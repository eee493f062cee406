#include "eval/rollout.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <exception>
#include <limits>

#include "eval/fault_injection.h"
#include "sim/mujoco_errors.h"

namespace rsim::eval {
namespace {

using Clock = std::chrono::steady_clock;

double MillisecondsSince(Clock::time_point start) {
  return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

// Warning counters that mean the simulation went numerically wrong (MuJoCo may even have reset
// the state by itself); such an episode is `diverged`, never scored as if nothing happened.
const char* DivergenceWarning(const mjData& data) {
  if (data.warning[mjWARN_BADQACC].number > 0) return "bad qacc (MuJoCo reset the simulation)";
  if (data.warning[mjWARN_BADQPOS].number > 0) return "bad qpos";
  if (data.warning[mjWARN_BADQVEL].number > 0) return "bad qvel";
  return nullptr;
}

}  // namespace

std::string_view OutcomeName(Outcome outcome) {
  switch (outcome) {
    case Outcome::kCompleted:
      return "completed";
    case Outcome::kDiverged:
      return "diverged";
    case Outcome::kPolicyError:
      return "policy_error";
    case Outcome::kActionInvalid:
      return "action_invalid";
    case Outcome::kSimError:
      return "sim_error";
    case Outcome::kPolicyTimeout:
      return "policy_timeout";
  }
  return "?";
}

double LatencyLimits::ViolationMs(bool first_call) const {
  const double budget = BudgetMs(first_call);
  return budget > 0 ? budget * violation_factor : std::numeric_limits<double>::infinity();
}

double LatencyLimits::HardLimitMs(bool first_call) const {
  return std::max(BudgetMs(first_call) * hard_factor, hard_floor_ms);
}

std::int64_t SteadyNowNs() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(Clock::now().time_since_epoch())
      .count();
}

Interval WilsonInterval(int successes, int trials, double z) {
  if (trials <= 0) return {0, 1};
  const double n = trials;
  const double p = successes / n;
  const double z2 = z * z;
  const double centre = (p + z2 / (2 * n)) / (1 + z2 / n);
  const double half = z * std::sqrt(p * (1 - p) / n + z2 / (4 * n * n)) / (1 + z2 / n);
  return {std::max(0.0, centre - half), std::min(1.0, centre + half)};
}

EpisodeRunner::EpisodeRunner(const mjModel& model, const sim::Task& task,
                             const sim::ActionMap& actions, policies::Policy& policy,
                             FrameSource* frames, RolloutConfig config)
    : own_model_(task.WritesModelAtReset() ? sim::CopyModel(model) : nullptr),
      model_(own_model_ ? *own_model_ : model),
      task_(task),
      actions_(actions),
      policy_(policy),
      frames_(frames),
      config_(config),
      data_(mj_makeData(&model_)),
      state_(actions.dim()),
      action_(actions.dim()),
      schedule_(config.chunks) {}

EpisodeResult EpisodeRunner::Run(std::uint64_t seed, StepObserver* observer) {
  Fnv1a64 digest;
  EpisodeResult result = RunSteps(seed, observer, digest);
  digest.Add(data_->qpos, static_cast<std::size_t>(model_.nq));
  digest.Add(data_->qvel, static_cast<std::size_t>(model_.nv));
  result.digest = digest.value();
  return result;
}

EpisodeResult EpisodeRunner::RunSteps(std::uint64_t seed, StepObserver* observer, Fnv1a64& digest) {
  EpisodeResult result;
  result.seed = seed;
  result.policy_call_ms.reserve(static_cast<std::size_t>(config_.max_steps));
  schedule_.Reset();
  mjData& d = *data_;
  if (!ResetTask(seed, result)) return result;
  policy_.Reset(seed);
  if (observer) observer->OnReset(d);

  for (int step = 0; step < config_.max_steps; ++step) {
    if (config_.stop != nullptr && config_.stop->load(std::memory_order_relaxed)) {
      result.interrupted = true;
      result.detail = "interrupted at step " + std::to_string(step);
      break;
    }
    // Observe.
    std::span<const policies::ImageView> images;
    if (frames_ != nullptr) {
      const auto start = Clock::now();
      std::string error;
      const bool rendered = frames_->Render(d, &error);
      result.total.render_ms += MillisecondsSince(start);
      if (!rendered) {
        result.outcome = Outcome::kSimError;
        result.detail = "render: " + error;
        break;
      }
      images = frames_->images();
      if (observer) observer->OnObserved(step, images);
    }
    actions_.ReadState(d, state_);
    // Decide.
    if (!schedule_.Next(action_)) {
      if (!CallPolicy(step, images, result)) break;
      schedule_.Accept(step, action_);
    } else if (policy_.ObservesEveryStep() && !ObservePolicy(step, images, result)) {
      break;
    }
    if (!std::all_of(action_.begin(), action_.end(), [](double v) { return std::isfinite(v); })) {
      result.outcome = Outcome::kActionInvalid;
      result.detail = "policy returned a NaN or infinite action at step " + std::to_string(step);
      break;
    }
    // Act.
    if (PerturbActions())
      action_[0] = std::nextafter(action_[0], std::numeric_limits<double>::infinity());
    result.clamped_values += actions_.Apply(action_, d);
    if (!StepPhysics(step, result)) break;
    // Score.
    const double reward = task_.Reward(model_, d);
    digest.Add(&reward, 1);
    digest.Add(d.ctrl, static_cast<std::size_t>(model_.nu));
    result.sum_reward += reward;
    result.max_reward = std::max(result.max_reward, reward);
    const bool success = task_.IsSuccess(reward);
    result.success = result.success || success;
    result.success_at_end = success;
    result.steps = step + 1;
    if (observer) observer->OnStep(step, d, reward);
  }
  return result;
}

bool EpisodeRunner::ResetTask(std::uint64_t seed, EpisodeResult& result) {
  // Task code is C++ and may throw: it runs outside any jump region and wraps its own MuJoCo
  // calls (sim::Forward), whose errors arrive here as sim::MujocoError.
  try {
    if (own_model_) task_.ResetModel(*own_model_, seed);
    task_.Reset(model_, *data_, seed);
    result.reset_draws = task_.ResetDraws(seed);
    return true;
  } catch (const sim::MujocoError& e) {
    result.detail = std::string("reset: MuJoCo: ") + e.what();
  } catch (const std::exception& e) {
    result.detail = std::string("reset: ") + e.what();
  }
  result.outcome = Outcome::kSimError;
  return false;
}

bool EpisodeRunner::CallPolicy(int step, std::span<const policies::ImageView> images,
                               EpisodeResult& result) {
  const std::size_t dim = actions_.dim();
  policies::Observation obs{step, state_, images, data_.get()};
  const bool first_call = result.policy_calls == 0;
  const double hard_ms = config_.latency.HardLimitMs(first_call);
  const auto start = Clock::now();
  if (config_.watch != nullptr) {
    const std::int64_t start_ns =
        std::chrono::duration_cast<std::chrono::nanoseconds>(start.time_since_epoch()).count();
    config_.watch->started_ns.store(start_ns, std::memory_order_relaxed);
    config_.watch->deadline_ns.store(start_ns + static_cast<std::int64_t>(hard_ms * 1e6),
                                     std::memory_order_release);
  }
  bool thrown = false;
  bool invalid = false;
  try {
    policy_.Act(obs, schedule_.chunk());
  } catch (const policies::InvalidActionError& e) {
    thrown = invalid = true;
    result.detail = std::string("policy: ") + e.what();
  } catch (const std::exception& e) {
    thrown = true;
    result.detail = std::string("policy: ") + e.what();
  } catch (...) {
    thrown = true;
    result.detail = "policy: unknown exception";
  }
  if (config_.watch != nullptr) config_.watch->deadline_ns.store(0, std::memory_order_release);
  if (thrown) {
    result.outcome = invalid ? Outcome::kActionInvalid : Outcome::kPolicyError;
    return false;
  }
  const double ms = MillisecondsSince(start);
  result.total.policy_ms += ms;
  result.policy_call_ms.push_back(ms);
  ++result.policy_calls;
  if (ms > hard_ms) {
    // Its answer comes too late to be used: nothing of it is applied.
    result.outcome = Outcome::kPolicyTimeout;
    char text[200];
    std::snprintf(text, sizeof(text),
                  "policy call %d at step %d took %.1f ms; hard limit %.1f ms (max(%g x "
                  "budget %g ms, floor %g ms))",
                  result.policy_calls, step, ms, hard_ms, config_.latency.hard_factor,
                  config_.latency.BudgetMs(first_call), config_.latency.hard_floor_ms);
    result.detail = text;
    return false;
  }
  if (ms > config_.latency.ViolationMs(first_call)) ++result.budget_violations;
  const policies::ActionChunk& chunk = schedule_.chunk();
  if (chunk.rows < 1 || chunk.dim != static_cast<int>(dim) ||
      chunk.values.size() != static_cast<std::size_t>(chunk.rows) * dim) {
    result.outcome = Outcome::kActionInvalid;
    result.detail = "policy returned a chunk of " + std::to_string(chunk.rows) + " x " +
                    std::to_string(chunk.dim) + "; expected rows >= 1 x " + std::to_string(dim);
    return false;
  }
  return true;
}

bool EpisodeRunner::ObservePolicy(int step, std::span<const policies::ImageView> images,
                                  EpisodeResult& result) {
  const auto start = Clock::now();
  try {
    policy_.Observe({step, state_, images, data_.get()});
  } catch (const std::exception& e) {
    result.outcome = Outcome::kPolicyError;
    result.detail = "policy: observing step " + std::to_string(step) + ": " + e.what();
    return false;
  }
  result.total.policy_ms += MillisecondsSince(start);
  return true;
}

bool EpisodeRunner::StepPhysics(int step, EpisodeResult& result) {
  mjData& d = *data_;
  std::string error;
  const auto start = Clock::now();
  auto physics = [&] { task_.Step(model_, d, config_.substeps); };
  const bool stepped = sim::Guarded(physics, &error);
  result.total.physics_ms += MillisecondsSince(start);
  if (!stepped) {
    result.outcome = Outcome::kSimError;
    result.detail = "MuJoCo: " + error;
    return false;
  }
  if (const char* why = DivergenceWarning(d)) {
    result.outcome = Outcome::kDiverged;
    result.detail = std::string("diverged at step ") + std::to_string(step) + ": " + why;
    return false;
  }
  return true;
}

}  // namespace rsim::eval
