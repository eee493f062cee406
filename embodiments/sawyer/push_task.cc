// Push a puck onto a goal marked on the table (Meta-World push-v3-like; benchmarks.md §1.4).
// Success when the puck's centre is within 0.05 m of the goal in the table plane; the reward is
// 1 at success and a shaped 0.5 * clip(1 - (d - 0.05) / 0.3, 0, 1) below it.

#include <algorithm>
#include <cmath>

#include "sim/scene_task.h"

namespace rsim::embodiments::sawyer::push {
constexpr double kSuccessDistance = 0.05;  // m, puck centre to goal, in the table plane
constexpr double kShapingDistance = 0.3;   // m beyond the success radius where shaping reaches 0

class Push : public sim::SceneTask {
 public:
  Push(const sim::TaskSpec& spec, const mjModel& model)
      : SceneTask(spec, model), puck_body_(Require(model, mjOBJ_BODY, "puck")) {
    PlaceFreeJoint(model, "puck_joint", "puck_x", "puck_y");
    goal_mocap_ = PlaceMocap(model, "goal", "goal_x", "goal_y");
  }

  double Reward(const mjModel&, const mjData& data) const override {
    const double* p = data.xpos + 3 * puck_body_;
    const double* g = data.mocap_pos + 3 * goal_mocap_;
    const double d = std::hypot(p[0] - g[0], p[1] - g[1]);
    if (d <= kSuccessDistance) return 1.0;
    return 0.5 * std::clamp(1.0 - (d - kSuccessDistance) / kShapingDistance, 0.0, 1.0);
  }
  double max_reward() const override { return 1.0; }

 private:
  int puck_body_, goal_mocap_ = -1;
};

std::unique_ptr<sim::Task> CreateTask(const sim::TaskSpec& spec, const mjModel& model) {
  return std::make_unique<Push>(spec, model);
}

}  // namespace rsim::embodiments::sawyer::push
