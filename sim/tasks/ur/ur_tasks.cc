#include "sim/tasks/ur/ur_tasks.h"

#include <algorithm>
#include <cmath>

#include "manifest/error.h"
#include "sim/tasks/task_util.h"

namespace rsim::sim::tasks {
namespace {

// Reads objects.<path...> as a number, or `fallback` when absent.
double ObjectNumber(const TaskSpec& spec, const nlohmann::json::json_pointer& path,
                    double fallback) {
  if (!spec.objects.contains(path)) return fallback;
  const nlohmann::json& value = spec.objects.at(path);
  if (!value.is_number()) {
    throw Error(spec.file.string() + ": error: objects" + path.to_string() +
                " must be a number; got " + value.dump());
  }
  return value.get<double>();
}

class PushToTarget : public Task {
 public:
  PushToTarget(const TaskSpec& spec, const mjModel& model)
      : spec_(spec),
        key_(RequireKeyframe(model, spec)),
        block_joint_(RequireId(model, spec, mjOBJ_JOINT, "block_joint")),
        block_body_(model.jnt_bodyid[block_joint_]),
        goal_mocap_(model.body_mocapid[RequireId(model, spec, mjOBJ_BODY, "goal")]),
        block_x_(Range(spec, "block_x")),
        block_y_(Range(spec, "block_y")),
        goal_x_(Range(spec, "goal_x")),
        goal_y_(Range(spec, "goal_y")) {
    RequireId(model, spec, mjOBJ_GEOM, "block");
    RequireId(model, spec, mjOBJ_GEOM, "table");
    if (goal_mocap_ < 0) {
      throw Error(spec.file.string() + ": error: task '" + spec.name +
                  "' needs body 'goal' to be a mocap body in " + spec.scene_xml.string());
    }
    rest_height_ = 0.5 * ObjectNumber(spec, "/block/size_m/2"_json_pointer, 0.05);
    success_distance_ = ObjectNumber(spec, "/success_distance_m"_json_pointer, 0.05);
  }

  void Reset(const mjModel& model, mjData& data, std::uint64_t seed) const override {
    ResetToKeyframe(model, data, key_);
    SeededUniform random(seed);
    const double bx = random.In(block_x_.first, block_x_.second);
    const double by = random.In(block_y_.first, block_y_.second);
    const double gx = random.In(goal_x_.first, goal_x_.second);
    const double gy = random.In(goal_y_.first, goal_y_.second);
    const int adr = model.jnt_qposadr[block_joint_];
    data.qpos[adr + 0] = bx;
    data.qpos[adr + 1] = by;
    data.mocap_pos[3 * goal_mocap_ + 0] = gx;
    data.mocap_pos[3 * goal_mocap_ + 1] = gy;
    Forward(model, data);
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
  TaskSpec spec_;
  int key_;
  int block_joint_, block_body_, goal_mocap_;
  std::pair<double, double> block_x_, block_y_, goal_x_, goal_y_;
  double rest_height_ = 0.025;
  double success_distance_ = 0.05;
};

}  // namespace

std::unique_ptr<Task> CreateUrPushToTarget(const TaskSpec& spec, const mjModel& model) {
  return std::make_unique<PushToTarget>(spec, model);
}

}  // namespace rsim::sim::tasks
