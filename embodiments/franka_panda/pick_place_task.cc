// LIBERO-style pick-and-place on the Franka Panda: the cube into the basket. Reward stages: 1 both
// fingers touch the cube off the table; 2 the cube is over the basket's floor, off the table; 3 it
// rests inside the basket, below the rim, released (no finger contact, speed under 5 cm/s),
// touching it.

#include <cmath>

#include "sim/scene_task.h"

namespace rsim::embodiments::franka_panda::pick_place {
namespace {

// The basket's geometry (scene.xml): inner floor half-width, floor top and rim heights in its
// body frame.
constexpr double kInnerHalf = 0.08;
constexpr double kFloorTop = 0.006;
constexpr double kRim = 0.066;
// "Resting": the cube's centre moves slower than this (m/s).
constexpr double kRestSpeed = 0.05;

class PickPlace : public sim::SceneTask {
 public:
  PickPlace(const sim::TaskSpec& spec, const mjModel& model)
      : SceneTask(spec, model),
        cube_body_(Require(model, mjOBJ_BODY, "cube")),
        basket_body_(Require(model, mjOBJ_BODY, "basket")),
        cube_({Require(model, mjOBJ_GEOM, "cube")}),
        table_({Require(model, mjOBJ_GEOM, "table")}),
        basket_(Geoms(model, {"basket"})),
        left_(Geoms(model, {"left_finger"})),
        right_(Geoms(model, {"right_finger"})) {
    cube_dof_ =
        model.jnt_dofadr[PlaceFreeJoint(model, "cube_joint", "cube_x", "cube_y", "cube_yaw")];
    PlaceFreeJoint(model, "basket_joint", "basket_x", "basket_y");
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
    const bool table = sim::InContact(data, cube_, table_);
    const bool left = sim::InContact(data, cube_, left_);
    const bool right = sim::InContact(data, cube_, right_);
    // Linear velocity of the cube's free joint (world frame).
    const double* cv = data.qvel + cube_dof_;
    const double speed = std::sqrt(cv[0] * cv[0] + cv[1] * cv[1] + cv[2] * cv[2]);
    double reward = 0;
    if (left && right && !table) reward = 1;
    if (over && !table) reward = 2;
    if (over && below_rim && !table && !left && !right && speed < kRestSpeed &&
        sim::InContact(data, cube_, basket_)) {
      reward = 3;
    }
    return reward;
  }
  double max_reward() const override { return 3; }

 private:
  int cube_body_, basket_body_;
  std::set<int> cube_, table_, basket_, left_, right_;
  int cube_dof_ = -1;
};

}  // namespace

std::unique_ptr<sim::Task> CreateTask(const sim::TaskSpec& spec, const mjModel& model) {
  return std::make_unique<PickPlace>(spec, model);
}

}  // namespace rsim::embodiments::franka_panda::pick_place
