#include "sim/tasks/sawyer/sawyer_tasks.h"

#include <algorithm>
#include <cmath>

#include "manifest/error.h"
#include "sim/tasks/task_util.h"

namespace rsim::sim::tasks {
namespace {

constexpr double kSuccessDistance = 0.05;  // m, puck centre to goal, in the table plane
constexpr double kShapingDistance = 0.3;   // m beyond the success radius where shaping reaches 0

class Push : public Task {
 public:
  Push(const TaskSpec& spec, const mjModel& model)
      : spec_(spec),
        key_(RequireKeyframe(model, spec)),
        puck_joint_(RequireId(model, spec, mjOBJ_JOINT, "puck_joint")),
        puck_body_(RequireId(model, spec, mjOBJ_BODY, "puck")),
        goal_mocap_(model.body_mocapid[RequireId(model, spec, mjOBJ_BODY, "goal")]),
        puck_x_(Range(spec, "puck_x")),
        puck_y_(Range(spec, "puck_y")),
        goal_x_(Range(spec, "goal_x")),
        goal_y_(Range(spec, "goal_y")) {
    if (goal_mocap_ < 0) {
      throw Error(spec.file.string() + ": error: task '" + spec.name + "' needs body 'goal' in " +
                  spec.scene_xml.string() + " to be a mocap body");
    }
  }

  void Reset(const mjModel& model, mjData& data, std::uint64_t seed) const override {
    ResetToKeyframe(model, data, key_);
    SeededUniform random(seed);
    const double puck_x = random.In(puck_x_.first, puck_x_.second);
    const double puck_y = random.In(puck_y_.first, puck_y_.second);
    const double goal_x = random.In(goal_x_.first, goal_x_.second);
    const double goal_y = random.In(goal_y_.first, goal_y_.second);
    double* puck = data.qpos + model.jnt_qposadr[puck_joint_];
    puck[0] = puck_x;
    puck[1] = puck_y;
    data.mocap_pos[3 * goal_mocap_ + 0] = goal_x;
    data.mocap_pos[3 * goal_mocap_ + 1] = goal_y;
    Forward(model, data);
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
  TaskSpec spec_;
  int key_;
  int puck_joint_, puck_body_, goal_mocap_;
  std::pair<double, double> puck_x_, puck_y_, goal_x_, goal_y_;
};

}  // namespace

std::unique_ptr<Task> CreateSawyerPush(const TaskSpec& spec, const mjModel& model) {
  return std::make_unique<Push>(spec, model);
}

}  // namespace rsim::sim::tasks
