#pragma once

// PushT on rsim's planar MuJoCo scene (benchmarks.md section 1.2, embodiments.md section 4).
// Reward = coverage of the goal T by the block, exactly, in [0, 1]; success at coverage
// >= 0.95 (gym-pusht rewards clip(coverage / 0.95, 0, 1); rsim records the coverage itself).
//
// The scene mirrors PushT's y axis (scenes/pusht/robot.xml): world (m) = (0.001 x,
// 0.001 (512 - y)) and a PushT angle theta is -theta in the world. The helpers below convert.

#include <memory>
#include <string>

#include <mujoco/mujoco.h>

#include "sim/task.h"
#include "sim/tasks/pusht/coverage.h"

namespace rsim::sim::tasks {

inline constexpr double kPushtMetresPerUnit = 0.001;
inline constexpr double kPushtWorkspace = 512;  // units

// World (m, rad, right-handed, z up) <-> PushT (units, y down).
pusht::Pose2 PushtFromWorld(double x, double y, double theta);
void WorldFromPusht(const pusht::Pose2& pose, double& x, double& y, double& theta);

// Where the PushT scene keeps its state: the pusher's and the block's joints. Built from a
// compiled scene (throws rsim::Error naming what is missing, against `scene` in the message).
// Poses are read from qpos, so they are exact right after mj_step (xpos lags by one step).
class PushtLayout {
 public:
  PushtLayout(const mjModel& model, const std::string& scene);

  pusht::Point2 Pusher(const mjData& data) const;  // PushT units
  pusht::Pose2 Block(const mjData& data) const;    // the T frame, PushT units
  void SetBlock(mjData& data, const pusht::Pose2& pose) const;
  void SetPusher(mjData& data, const pusht::Point2& position) const;  // qpos only
  const pusht::Pose2& goal() const { return goal_; }                  // the scene's goal marker

 private:
  int pusher_x_, pusher_y_, block_x_, block_y_, block_theta_;  // qpos addresses
  pusht::Point2 hinge_;       // the hinge anchor in the block's body frame (m)
  pusht::Point2 frame_zero_;  // body_pos - slide ref: the body frame at slide qpos 0 (m)
  pusht::Pose2 goal_;
};

// Reset: pusher xy ~ U{50..449} and block xy ~ U{100..399} (integers, like numpy's randint),
// block angle ~ N(0, 1) (Box-Muller), all drawn from the seed in gym-pusht's order. A pusher
// drawn within 2 units of the block is redrawn (gym-pusht lets its kinematic agent start inside
// the T), so the episode never starts in deep penetration.
std::unique_ptr<Task> CreatePushtPushT(const TaskSpec& spec, const mjModel& model);

}  // namespace rsim::sim::tasks
