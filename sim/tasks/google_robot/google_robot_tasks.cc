#include "sim/tasks/google_robot/google_robot_tasks.h"

#include <algorithm>
#include <cmath>

#include "manifest/error.h"
#include "sim/tasks/task_util.h"

namespace rsim::sim::tasks {
namespace {

// objects.<path> as a number; throws rsim::Error naming the task file when missing or not a number.
double RequireObjectNumber(const TaskSpec& spec, const std::string& path) {
  const nlohmann::json::json_pointer pointer(path);
  if (!spec.objects.contains(pointer) || !spec.objects.at(pointer).is_number()) {
    throw Error(spec.file.string() + ": error: objects" + path +
                " is missing or not a number; expected metres");
  }
  return spec.objects.at(pointer).get<double>();
}

class PickCan : public Task {
 public:
  PickCan(const TaskSpec& spec, const mjModel& model)
      : spec_(spec),
        key_(RequireKeyframe(model, spec)),
        can_joint_(RequireId(model, spec, mjOBJ_JOINT, "can_joint")),
        can_body_(model.jnt_bodyid[can_joint_]),
        can_({RequireId(model, spec, mjOBJ_GEOM, "can")}),
        table_({RequireId(model, spec, mjOBJ_GEOM, "table")}),
        right_(GeomsOfBodies(model, spec, {"link_finger_right"})),
        left_(GeomsOfBodies(model, spec, {"link_finger_left"})),
        x_(Range(spec, "can_x")),
        y_(Range(spec, "can_y")),
        half_height_(0.5 * RequireObjectNumber(spec, "/can/height_m")),
        radius_(RequireObjectNumber(spec, "/can/radius_m")),
        table_top_(RequireObjectNumber(spec, "/table_top_z_m")),
        lift_(RequireObjectNumber(spec, "/lift_height_m")) {}

  void Reset(const mjModel& model, mjData& data, std::uint64_t seed) const override {
    ResetToKeyframe(model, data, key_);
    SeededUniform random(seed);
    const double x = random.In(x_.first, x_.second);
    const double y = random.In(y_.first, y_.second);
    const int adr = model.jnt_qposadr[can_joint_];
    data.qpos[adr + 0] = x;
    data.qpos[adr + 1] = y;
    Forward(model, data);
  }

  double Reward(const mjModel&, const mjData& data) const override {
    const bool right = InContact(data, can_, right_);
    const bool left = InContact(data, can_, left_);
    const bool table = InContact(data, can_, table_);
    // The can's lowest point, allowing for tilt: centre height minus the half-height projected on z
    // and the radius's reach below the centre.
    const double* xmat = data.xmat + 9 * can_body_;
    const double axis_z = xmat[8];  // the can's axis, z component
    const double radius_reach = radius_ * std::sqrt(std::max(0.0, 1.0 - axis_z * axis_z));
    const double bottom =
        data.xpos[3 * can_body_ + 2] - half_height_ * std::abs(axis_z) - radius_reach;
    double reward = 0;
    if (right || left) reward = 1;
    if (right && left) reward = 2;
    if (right && left && !table) reward = 3;
    if (right && left && !table && bottom - table_top_ >= lift_) reward = 4;
    return reward;
  }
  double max_reward() const override { return 4; }

 private:
  TaskSpec spec_;
  int key_;
  int can_joint_, can_body_;
  std::set<int> can_, table_, right_, left_;
  std::pair<double, double> x_, y_;
  double half_height_, radius_, table_top_, lift_;
};

}  // namespace

std::unique_ptr<Task> CreateGoogleRobotPickCan(const TaskSpec& spec, const mjModel& model) {
  return std::make_unique<PickCan>(spec, model);
}

}  // namespace rsim::sim::tasks
