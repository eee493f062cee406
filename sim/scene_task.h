#pragma once

// What every task on an MJCF scene shares: the task file and the reset keyframe resolved when
// the task is built, name lookups that fail naming the task file and the scene, `randomize`
// ranges, contact queries between sets of geoms, and the seeded reset randomness.
//
// Failure modes: the constructor and the lookups throw rsim::InputError (a missing keyframe, at
// task.yaml's line) or rsim::Error naming task.yaml and the scene, so a task on a scene that
// lacks a name it needs fails when it is built, never during an episode.

#include <cstdint>
#include <optional>
#include <set>
#include <string>
#include <string_view>
#include <vector>

#include <mujoco/mujoco.h>

#include "sim/mujoco_errors.h"
#include "sim/task.h"

namespace rsim::sim {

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

// A `randomize` range [lo, hi] of task.yaml.
struct UniformRange {
  double lo = 0, hi = 0;
  double Draw(SeededUniform& random) const { return random.In(lo, hi); }
};

// Throws rsim::Error naming the task file when `name` is not an object of `type` in the model.
int RequireId(const mjModel& model, const TaskSpec& spec, int type, const std::string& name);

// The id of keyframe `spec.keyframe`. Throws rsim::InputError at task.yaml's `keyframe`
// (file:line:col) naming the scene and the keyframes it defines.
int RequireKeyframe(const mjModel& model, const TaskSpec& spec);

// The geoms of the bodies named `bodies` (e.g. a gripper's finger links).
std::set<int> GeomsOfBodies(const mjModel& model, const TaskSpec& spec,
                            const std::vector<std::string>& bodies);

// True when any active contact pairs a geom of `a` with a geom of `b`.
bool InContact(const mjData& data, const std::set<int>& a, const std::set<int>& b);

// The position of body `body` in the frame of body `frame`: R_frame^T (p_body - p_frame).
void PositionInFrame(const mjData& data, int body, int frame, double local[3]);

// A two-finger grasp of one object that rests on a table, judged by contacts: the first reward
// stages that rsim's pick tasks share.
class TwoFingerGrasp {
 public:
  struct Contacts {
    bool a = false, b = false;  // finger a, finger b touch the object
    bool table = false;         // the object touches the table
    bool any() const { return a || b; }
    bool both() const { return a && b; }
    // 1 a finger touches the object, 2 both do, 3 both and it is off the table; else 0.
    int Stage() const { return both() ? (table ? 2 : 3) : (any() ? 1 : 0); }
  };

  // The object and the table are geoms; each finger is the geoms of its body. Throws
  // rsim::Error naming the task file and the missing name.
  TwoFingerGrasp(const mjModel& model, const TaskSpec& spec, const std::string& object_geom,
                 const std::string& table_geom, const std::string& finger_a_body,
                 const std::string& finger_b_body);
  Contacts Read(const mjData& data) const;
  const std::set<int>& object() const { return object_; }
  int object_geom() const { return *object_.begin(); }

 private:
  std::set<int> object_, table_, finger_a_, finger_b_;
};

// Puts free joint `joint` at (x, y), keeping the keyframe's height and orientation; with `yaw`,
// also turns it to that angle about the world z axis, flat.
void PlaceFree(const mjModel& model, mjData& data, int joint, double x, double y);
void PlaceFlat(const mjModel& model, mjData& data, int joint, double x, double y, double yaw);

// The base of rsim's scene tasks: the spec and the keyframe, lookups against them, and the reset
// most tasks need, declared rather than written: objects placed at (x, y) (and a yaw) drawn from
// task.yaml's `randomize` ranges.
class SceneTask : public Task {
 public:
  // The keyframe's state (qpos, qvel, ctrl, mocap), then each declared placement in the order it
  // was declared (drawing x, y, then its yaw, from the episode's seed), then mj_forward. A task
  // whose reset is more than placements overrides it.
  void Reset(const mjModel& model, mjData& data, std::uint64_t seed) const override;

 protected:
  SceneTask(const TaskSpec& spec, const mjModel& model);

  const TaskSpec& spec() const { return spec_; }
  int key() const { return key_; }
  int Require(const mjModel& model, int type, const std::string& name) const {
    return RequireId(model, spec_, type, name);
  }
  // The mocap id of body `body`; throws unless it is a mocap body.
  int RequireMocap(const mjModel& model, const std::string& body) const;
  std::set<int> Geoms(const mjModel& model, const std::vector<std::string>& bodies) const {
    return GeomsOfBodies(model, spec_, bodies);
  }
  // The [lo, hi] range `name` of the task's `randomize` block; throws rsim::Error if missing.
  UniformRange Range(const std::string& name) const;

  // Declares a placement of free joint `joint` at x ~ randomize.<x>, y ~ randomize.<y>, keeping
  // the keyframe's height and orientation, or with `yaw` set, turned to yaw ~ randomize.<yaw>
  // about the world z axis. Returns the joint's id. Throws rsim::Error for a missing name.
  int PlaceFreeJoint(const mjModel& model, const std::string& joint, const std::string& x,
                     const std::string& y, const std::string& yaw = {});
  // Declares a placement of mocap body `body` at (x, y) drawn the same way; returns its mocap id.
  int PlaceMocap(const mjModel& model, const std::string& body, const std::string& x,
                 const std::string& y);

  // Puts `data` in the keyframe's state and returns the episode's stream of draws (for a
  // Reset override).
  SeededUniform StartReset(const mjModel& model, mjData& data, std::uint64_t seed) const;

 private:
  struct Placement {
    int joint = -1;  // a free joint's id, or
    int mocap = -1;  // a mocap body's id
    UniformRange x, y;
    std::optional<UniformRange> yaw;
  };

  TaskSpec spec_;
  int key_;
  std::vector<Placement> placements_;
};

}  // namespace rsim::sim
