#include "sim/tasks/so100_follower/so100_follower_tasks.h"

#include <cmath>
#include <string>

#include "manifest/error.h"
#include "sim/tasks/task_util.h"

namespace rsim::sim::tasks {
namespace {

// A number of the task's `objects` block, e.g. "lift_height_m".
double ObjectNumber(const TaskSpec& spec, const std::string& key) {
  if (!spec.objects.contains(key) || !spec.objects.at(key).is_number()) {
    throw Error(spec.file.string() + ": error: objects." + key +
                " is missing or not a number; expected metres");
  }
  return spec.objects.at(key).get<double>();
}

class PickLift : public Task {
 public:
  PickLift(const TaskSpec& spec, const mjModel& model)
      : spec_(spec),
        key_(RequireKeyframe(model, spec)),
        cube_joint_(RequireId(model, spec, mjOBJ_JOINT, "cube_joint")),
        cube_body_(model.jnt_bodyid[cube_joint_]),
        cube_({RequireId(model, spec, mjOBJ_GEOM, "cube")}),
        table_({RequireId(model, spec, mjOBJ_GEOM, "table")}),
        fixed_jaw_(GeomsOfBodies(model, spec, {"Fixed_Jaw"})),
        moving_jaw_(GeomsOfBodies(model, spec, {"Moving_Jaw"})),
        x_(Range(spec, "cube_x")),
        y_(Range(spec, "cube_y")),
        yaw_(Range(spec, "cube_yaw")),
        lift_(ObjectNumber(spec, "lift_height_m")) {
    const int key = RequireId(model, spec, mjOBJ_KEY, spec.keyframe);
    rest_z_ = model.key_qpos[key * model.nq + model.jnt_qposadr[cube_joint_] + 2];
  }

  void Reset(const mjModel& model, mjData& data, std::uint64_t seed) const override {
    ResetToKeyframe(model, data, key_);
    SeededUniform random(seed);
    const double x = random.In(x_.first, x_.second);
    const double y = random.In(y_.first, y_.second);
    const double yaw = random.In(yaw_.first, yaw_.second);
    double* q = data.qpos + model.jnt_qposadr[cube_joint_];
    q[0] = x;
    q[1] = y;
    q[3] = std::cos(0.5 * yaw);
    q[4] = 0;
    q[5] = 0;
    q[6] = std::sin(0.5 * yaw);
    Forward(model, data);
  }

  double Reward(const mjModel&, const mjData& data) const override {
    const bool fixed = InContact(data, cube_, fixed_jaw_);
    const bool moving = InContact(data, cube_, moving_jaw_);
    const bool table = InContact(data, cube_, table_);
    const double height = data.xpos[3 * cube_body_ + 2] - rest_z_;
    double reward = 0;
    if (fixed || moving) reward = 1;
    if (fixed && moving) reward = 2;
    if (fixed && moving && !table) reward = 3;
    if ((fixed || moving) && !table && height >= lift_) reward = 4;
    return reward;
  }
  double max_reward() const override { return 4; }

 private:
  TaskSpec spec_;
  int key_;
  int cube_joint_, cube_body_;
  std::set<int> cube_, table_, fixed_jaw_, moving_jaw_;
  std::pair<double, double> x_, y_, yaw_;
  double lift_;
  double rest_z_ = 0;
};

}  // namespace

std::unique_ptr<Task> CreateSo100PickLift(const TaskSpec& spec, const mjModel& model) {
  return std::make_unique<PickLift>(spec, model);
}

}  // namespace rsim::sim::tasks
