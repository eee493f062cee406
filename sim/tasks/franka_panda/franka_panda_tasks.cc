#include "sim/tasks/franka_panda/franka_panda_tasks.h"

#include <cmath>

#include "sim/tasks/task_util.h"

namespace rsim::sim::tasks {
namespace {

// The basket's geometry (scene.xml): inner floor half-width, floor top and rim heights in its
// body frame.
constexpr double kInnerHalf = 0.08;
constexpr double kFloorTop = 0.006;
constexpr double kRim = 0.066;
// "Resting": the cube's centre moves slower than this (m/s).
constexpr double kRestSpeed = 0.05;

class PickPlace : public Task {
 public:
  PickPlace(const TaskSpec& spec, const mjModel& model)
      : spec_(spec),
        key_(RequireKeyframe(model, spec)),
        cube_joint_(RequireId(model, spec, mjOBJ_JOINT, "cube_joint")),
        cube_dof_(model.jnt_dofadr[cube_joint_]),
        basket_joint_(RequireId(model, spec, mjOBJ_JOINT, "basket_joint")),
        cube_body_(RequireId(model, spec, mjOBJ_BODY, "cube")),
        basket_body_(RequireId(model, spec, mjOBJ_BODY, "basket")),
        cube_({RequireId(model, spec, mjOBJ_GEOM, "cube")}),
        table_({RequireId(model, spec, mjOBJ_GEOM, "table")}),
        basket_(GeomsOfBodies(model, spec, {"basket"})),
        left_(GeomsOfBodies(model, spec, {"left_finger"})),
        right_(GeomsOfBodies(model, spec, {"right_finger"})),
        cube_x_(Range(spec, "cube_x")),
        cube_y_(Range(spec, "cube_y")),
        cube_yaw_(Range(spec, "cube_yaw")),
        basket_x_(Range(spec, "basket_x")),
        basket_y_(Range(spec, "basket_y")) {}

  void Reset(const mjModel& model, mjData& data, std::uint64_t seed) const override {
    ResetToKeyframe(model, data, key_);
    SeededUniform random(seed);
    const double cube_x = random.In(cube_x_.first, cube_x_.second);
    const double cube_y = random.In(cube_y_.first, cube_y_.second);
    const double yaw = random.In(cube_yaw_.first, cube_yaw_.second);
    const double basket_x = random.In(basket_x_.first, basket_x_.second);
    const double basket_y = random.In(basket_y_.first, basket_y_.second);
    double* cube = data.qpos + model.jnt_qposadr[cube_joint_];
    cube[0] = cube_x;
    cube[1] = cube_y;
    cube[3] = std::cos(yaw / 2);
    cube[4] = 0;
    cube[5] = 0;
    cube[6] = std::sin(yaw / 2);
    double* basket = data.qpos + model.jnt_qposadr[basket_joint_];
    basket[0] = basket_x;
    basket[1] = basket_y;
    Forward(model, data);
  }

  double Reward(const mjModel&, const mjData& data) const override {
    // The cube's centre in the basket's frame: R^T (p_cube - p_basket).
    const double* p = data.xpos + 3 * cube_body_;
    const double* b = data.xpos + 3 * basket_body_;
    const double* r = data.xmat + 9 * basket_body_;
    const double d[3] = {p[0] - b[0], p[1] - b[1], p[2] - b[2]};
    double local[3];
    for (int i = 0; i < 3; ++i) local[i] = r[i] * d[0] + r[3 + i] * d[1] + r[6 + i] * d[2];
    const bool over =
        std::abs(local[0]) < kInnerHalf && std::abs(local[1]) < kInnerHalf && local[2] > kFloorTop;
    const bool below_rim = local[2] < kRim;
    const bool table = InContact(data, cube_, table_);
    const bool left = InContact(data, cube_, left_);
    const bool right = InContact(data, cube_, right_);
    // Linear velocity of the cube's free joint (world frame).
    const double* cv = data.qvel + cube_dof_;
    const double speed = std::sqrt(cv[0] * cv[0] + cv[1] * cv[1] + cv[2] * cv[2]);
    double reward = 0;
    if (left && right && !table) reward = 1;
    if (over && !table) reward = 2;
    if (over && below_rim && !table && !left && !right && speed < kRestSpeed &&
        InContact(data, cube_, basket_)) {
      reward = 3;
    }
    return reward;
  }
  double max_reward() const override { return 3; }

 private:
  TaskSpec spec_;
  int key_;
  int cube_joint_, cube_dof_, basket_joint_, cube_body_, basket_body_;
  std::set<int> cube_, table_, basket_, left_, right_;
  std::pair<double, double> cube_x_, cube_y_, cube_yaw_, basket_x_, basket_y_;
};

}  // namespace

std::unique_ptr<Task> CreateFrankaPickPlace(const TaskSpec& spec, const mjModel& model) {
  return std::make_unique<PickPlace>(spec, model);
}

}  // namespace rsim::sim::tasks
