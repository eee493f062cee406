#pragma once

// Helpers the task implementations share: name lookups that fail with the scene named, contact
// queries between sets of geoms, and the seeded reset randomness.

#include <cstdint>
#include <set>
#include <string>
#include <vector>

#include <mujoco/mujoco.h>

#include "sim/mujoco_errors.h"
#include "sim/task.h"

namespace rsim::sim::tasks {

// Throws rsim::Error naming the task file when `name` is not an object of `type` in the model.
int RequireId(const mjModel& model, const TaskSpec& spec, int type, const std::string& name);

// The geoms of the bodies named `bodies` (e.g. a gripper's finger links).
std::set<int> GeomsOfBodies(const mjModel& model, const TaskSpec& spec,
                            const std::vector<std::string>& bodies);

// True when any active contact pairs a geom of `a` with a geom of `b`.
bool InContact(const mjData& data, const std::set<int>& a, const std::set<int>& b);

// Reset randomness drawn only from the episode seed: a SplitMix64 stream, so the draws are the
// same on every standard library (std::uniform_real_distribution is implementation-defined).
class SeededUniform {
 public:
  explicit SeededUniform(std::uint64_t seed) : state_(seed) {}
  double Next();  // in [0, 1)
  double In(double lo, double hi) { return lo + (hi - lo) * Next(); }

 private:
  std::uint64_t state_;
};

// The [lo, hi] range `name` of the task's `randomize` block; throws rsim::Error if missing.
std::pair<double, double> Range(const TaskSpec& spec, const std::string& name);

// The id of keyframe `spec.keyframe`, resolved when a task is built. Throws rsim::InputError at
// task.yaml's `keyframe` (file:line:col) naming the scene and the keyframes it defines.
int RequireKeyframe(const mjModel& model, const TaskSpec& spec);

// Loads keyframe `key` (from RequireKeyframe) into `data`: qpos, qvel, ctrl, mocap.
void ResetToKeyframe(const mjModel& model, mjData& data, int key);

}  // namespace rsim::sim::tasks
