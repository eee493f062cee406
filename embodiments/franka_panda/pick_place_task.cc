// LIBERO-style pick-and-place on the Franka Panda: the cube into the basket. Reward stages: 1 both
// fingers touch the cube off the table; 2 the cube is over the basket's floor, off the table; 3 it
// rests inside the basket, below the rim, released (no finger contact, speed under 5 cm/s),
// touching it.

#include <cmath>

#include "sim/scene_task.h"

namespace rsim::embodiments::franka_panda::pick_place {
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
        basket_(Geoms(model, {"basket"})),
        cube_body_(Require(model, mjOBJ_BODY, "cube")),
        basket_body_(Require(model, mjOBJ_BODY, "basket")),
        grasp_(model, spec, "cube", "table", "left_finger", "right_finger") {
    cube_dof_ =
        model.jnt_dofadr[PlaceFreeJoint(model, "cube_joint", "cube_x", "cube_y", "cube_yaw")];
    PlaceFreeJoint(model, "basket_joint", "basket_x", "basket_y");
  }

  double Reward(const mjModel&, const mjData& data) const override {
    // The cube's centre in the basket's frame: R^T (p_cube - p_basket).
    double local[3];
    sim::PositionInFrame(data, cube_body_, basket_body_, local);
    const bool over =
        std::abs(local[0]) < kInnerHalf && std::abs(local[1]) < kInnerHalf && local[2] > kFloorTop;
    const bool below_rim = local[2] < kRim;
    const sim::TwoFingerGrasp::Contacts fingers = grasp_.Read(data);
    const bool table = fingers.table, left = fingers.a, right = fingers.b;
    // Linear velocity of the cube's free joint (world frame).
    const double* cv = data.qvel + cube_dof_;
    const double speed = std::sqrt(cv[0] * cv[0] + cv[1] * cv[1] + cv[2] * cv[2]);
    double reward = 0;
    if (left && right && !table) reward = 1;
    if (over && !table) reward = 2;
    if (over && below_rim && !table && !left && !right && speed < kRestSpeed &&
        sim::InContact(data, grasp_.object(), basket_)) {
      reward = 3;
    }
    return reward;
  }
  double max_reward() const override { return 3; }

 private:
  std::set<int> basket_;
  int cube_body_, basket_body_;
  sim::TwoFingerGrasp grasp_;  // the cube, the table, the left and the right finger
  int cube_dof_ = -1;
};

std::unique_ptr<sim::Task> CreateTask(const sim::TaskSpec& spec, const mjModel& model) {
  return std::make_unique<PickPlace>(spec, model);
}

}  // namespace rsim::embodiments::franka_panda::pick_place
