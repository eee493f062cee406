#pragma once

// The policy interface: observations in, a chunk of actions (rows x dim, action units) out.
// Learned and scripted policies share it; scripted experts may also read the simulator state
// (privileged access), but act only through the action, like any policy.

#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include <mujoco/mujoco.h>

#include "core/error.h"
#include "sim/action_map.h"
#include "sim/task.h"

namespace rsim::nn {
class Model;
}

namespace rsim::policies {

struct OnnxContract;
struct RemoteEndpoint;

// An image in row-major HWC uint8 RGB, row 0 at the top.
struct ImageView {
  std::string feature_key;  // e.g. observation.images.top
  int width = 0, height = 0;
  std::span<const std::uint8_t> rgb;
};

struct Observation {
  int step = 0;                        // control step index in the episode
  std::span<const double> state;       // observation.state, in action units
  std::span<const ImageView> images;   // only the cameras the skill requires
  const mjData* privileged = nullptr;  // simulator state, for scripted experts only
};

// A chunk of actions: rows x dim, row-major.
struct ActionChunk {
  int rows = 0;
  int dim = 0;
  std::vector<double> values;  // rows * dim

  std::span<const double> Row(int r) const {
    return {values.data() + r * dim, static_cast<std::size_t>(dim)};
  }
  std::span<double> Row(int r) { return {values.data() + r * dim, static_cast<std::size_t>(dim)}; }
  void Resize(int r, int d) {
    rows = r;
    dim = d;
    values.resize(static_cast<std::size_t>(r) * d);
  }
};

// Thrown by Act() when what the policy produced cannot be an action (a served policy's reply of
// the wrong shape or type): the runner records the episode as action_invalid with this message.
class InvalidActionError : public Error {
 public:
  using Error::Error;
};

class Policy {
 public:
  virtual ~Policy() = default;
  // Starts an episode; all randomness of the episode derives from `seed`.
  virtual void Reset(std::uint64_t seed) = 0;
  // Fills `chunk` with at least one row of `dim` actions. May throw InvalidActionError (the
  // episode outcome action_invalid) or any other rsim::Error (policy_error).
  virtual void Act(const Observation& observation, ActionChunk& chunk) = 0;
  // Whether the policy reads every control step's observation, not only those of its calls (a
  // policy with an observation history, lerobot's n_obs_steps). The runner then passes it the
  // observation of each step between calls; Act still receives its own step's.
  virtual bool ObservesEveryStep() const { return false; }
  // The observation of a step on which the last call's chunk runs. Throws as Act does.
  virtual void Observe(const Observation& /*observation*/) {}
};

// What a policy is built against.
struct PolicyContext {
  const mjModel& model;
  const sim::TaskSpec& task;
  const sim::ActionMap& actions;
  // A skill's own ONNX weights and the I/O contract its manifest implies (policies/onnx_policy.h);
  // null for every other policy. Both outlive the policy.
  const nn::Model* onnx_model = nullptr;
  const OnnxContract* onnx_contract = nullptr;
  const nn::Model* onnx_encoder = nullptr;  // a diffusion policy's observation encoder
  // The task's scripted expert (embodiments/registry.h), for policies that wrap it; null when
  // the task has none.
  std::unique_ptr<Policy> (*expert)(const PolicyContext& context) = nullptr;
  // A served policy's endpoint (policies/remote_policy.h); null for every other policy.
  const RemoteEndpoint* remote = nullptr;
};

struct PolicyEntry {
  std::string name;
  std::string summary;
  std::unique_ptr<Policy> (*create)(const PolicyContext& context);
};

// The policies that serve any task, one line each (policies/registry.cc). Each task's scripted
// expert is registered with its embodiment (embodiments/registry.h).
const std::vector<PolicyEntry>& BuiltinPolicies();
// The built-in policy `name`, or null.
const PolicyEntry* FindBuiltinPolicy(std::string_view name);

}  // namespace rsim::policies
