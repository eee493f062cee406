// Push a block onto a goal marker with a flat pusher (benchmarks.md §1.7). Reward 1 on success,
// else 0.5 * max(0, 1 - d / 0.3) with d the block-goal distance in the table plane; success when
// the block's centre is within objects.success_distance_m of the goal while it rests on the table
// (centre within 1 cm of half its height). The UR10e runs this task too (ur10e/).

#include <algorithm>
#include <cmath>

#include "sim/scene_task.h"

namespace rsim::embodiments::ur5e::push_to_target {
class PushToTarget : public sim::SceneTask {
 public:
  PushToTarget(const sim::TaskSpec& spec, const mjModel& model)
      : SceneTask(spec, model),
        rest_height_(0.5 * spec.ObjectNumber("/block/size_m/2")),
        success_distance_(spec.ObjectNumber("/success_distance_m")) {
    block_body_ = model.jnt_bodyid[PlaceFreeJoint(model, "block_joint", "block_x", "block_y")];
    goal_mocap_ = PlaceMocap(model, "goal", "goal_x", "goal_y");
    Require(model, mjOBJ_GEOM, "block");
    Require(model, mjOBJ_GEOM, "table");
  }

  double Reward(const mjModel&, const mjData& data) const override {
    const double* block = data.xpos + 3 * block_body_;
    const double* goal = data.mocap_pos + 3 * goal_mocap_;
    const double d = std::hypot(block[0] - goal[0], block[1] - goal[1]);
    const bool resting = std::abs(block[2] - rest_height_) <= 0.01;
    if (d <= success_distance_ && resting) return 1.0;
    return 0.5 * std::max(0.0, 1.0 - d / 0.3);
  }
  double max_reward() const override { return 1.0; }

 private:
  double rest_height_, success_distance_;
  int block_body_ = -1, goal_mocap_ = -1;
};

std::unique_ptr<sim::Task> CreateTask(const sim::TaskSpec& spec, const mjModel& model) {
  return std::make_unique<PushToTarget>(spec, model);
}

}  // namespace rsim::embodiments::ur5e::push_to_target
