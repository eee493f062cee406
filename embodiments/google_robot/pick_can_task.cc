// SimplerEnv's pick coke can (benchmarks.md §1.5) on rsim's Google Robot: grasp the can standing
// on the table and lift it. Reward stages from the contacts between the can, the finger links and
// the table, and the can's height: 1 a finger touches the can; 2 both do; 3 both, off the table;
// 4 (success) both, its bottom at least objects.lift_height_m above the table top
// (objects.table_top_z_m). Scene contract: free joint `can_joint`, geoms `can` and `table`,
// bodies `link_finger_right` and `link_finger_left`.

#include <algorithm>
#include <cmath>

#include "sim/scene_task.h"

namespace rsim::embodiments::google_robot::pick_can {
class PickCan : public sim::SceneTask {
 public:
  PickCan(const sim::TaskSpec& spec, const mjModel& model)
      : SceneTask(spec, model),
        grasp_(model, spec, "can", "table", "link_finger_right", "link_finger_left"),
        half_height_(0.5 * spec.ObjectNumber("/can/height_m")),
        radius_(spec.ObjectNumber("/can/radius_m")),
        table_top_(spec.ObjectNumber("/table_top_z_m")),
        lift_(spec.ObjectNumber("/lift_height_m")) {
    can_body_ = model.jnt_bodyid[PlaceFreeJoint(model, "can_joint", "can_x", "can_y")];
  }

  double Reward(const mjModel&, const mjData& data) const override {
    const sim::TwoFingerGrasp::Contacts fingers = grasp_.Read(data);
    // The can's lowest point, allowing for tilt: centre height minus the half-height projected on z
    // and the radius's reach below the centre.
    const double* xmat = data.xmat + 9 * can_body_;
    const double axis_z = xmat[8];  // the can's axis, z component
    const double radius_reach = radius_ * std::sqrt(std::max(0.0, 1.0 - axis_z * axis_z));
    const double bottom =
        data.xpos[3 * can_body_ + 2] - half_height_ * std::abs(axis_z) - radius_reach;
    if (fingers.both() && !fingers.table && bottom - table_top_ >= lift_) return 4;
    return fingers.Stage();
  }
  double max_reward() const override { return 4; }

 private:
  sim::TwoFingerGrasp grasp_;  // the can, the table, the right and the left finger
  double half_height_, radius_, table_top_, lift_;
  int can_body_ = -1;
};

std::unique_ptr<sim::Task> CreateTask(const sim::TaskSpec& spec, const mjModel& model) {
  return std::make_unique<PickCan>(spec, model);
}

}  // namespace rsim::embodiments::google_robot::pick_can
