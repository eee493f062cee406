#pragma once

// rsim's PushT (embodiments/pusht/NOTES.md; benchmarks.md section 1.2, embodiments.md section 4):
// what its task (push_t_task.cc) and expert (push_t_expert.cc) share about the planar scene.
//
// The scene mirrors PushT's y axis (embodiments/pusht/robot.xml): world (m) = (0.001 x,
// 0.001 (512 - y)) and a PushT angle theta is -theta in the world. The helpers below convert.

#include <string>

#include <mujoco/mujoco.h>

#include "embodiments/pusht/coverage.h"
#include "sim/task.h"

namespace rsim::embodiments::pusht {

inline constexpr double kPushtMetresPerUnit = 0.001;
inline constexpr double kPushtWorkspace = 512;  // units

// World (m, rad, right-handed, z up) <-> PushT (units, y down).
Pose2 PushtFromWorld(double x, double y, double theta);
void WorldFromPusht(const Pose2& pose, double& x, double& y, double& theta);

// Where the PushT scene keeps its state: the pusher's and the block's joints. Built from a
// compiled scene (throws rsim::Error naming what is missing, against `scene` in the message).
// Poses are read from qpos, so they are exact right after mj_step (xpos lags by one step).
class PushtLayout {
 public:
  PushtLayout(const mjModel& model, const std::string& scene);

  Point2 Pusher(const mjData& data) const;  // PushT units
  Pose2 Block(const mjData& data) const;    // the T frame, PushT units
  void SetBlock(mjData& data, const Pose2& pose) const;
  void SetPusher(mjData& data, const Point2& position) const;  // qpos only
  const Pose2& goal() const { return goal_; }                  // the scene's goal marker

 private:
  int pusher_x_, pusher_y_, block_x_, block_y_, block_theta_;  // qpos addresses
  Point2 hinge_;       // the hinge anchor in the block's body frame (m)
  Point2 frame_zero_;  // body_pos - slide ref: the body frame at slide qpos 0 (m)
  Pose2 goal_;
};

}  // namespace rsim::embodiments::pusht
