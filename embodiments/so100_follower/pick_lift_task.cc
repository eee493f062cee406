// Lift the cube by objects.lift_height_m with the SO-100 follower. Reward stages: 1 one jaw
// touches the cube; 2 both do; 3 both, off the table; 4 held (a jaw in contact, off the table) at
// least the lift height above its rest height.

#include "sim/scene_task.h"

namespace rsim::embodiments::so100_follower::pick_lift {
class PickLift : public sim::SceneTask {
 public:
  PickLift(const sim::TaskSpec& spec, const mjModel& model)
      : SceneTask(spec, model),
        lift_(spec.ObjectNumber("/lift_height_m")),
        grasp_(model, spec, "cube", "table", "Fixed_Jaw", "Moving_Jaw") {
    const int cube_joint = PlaceFreeJoint(model, "cube_joint", "cube_x", "cube_y", "cube_yaw");
    cube_body_ = model.jnt_bodyid[cube_joint];
    rest_z_ = model.key_qpos[key() * model.nq + model.jnt_qposadr[cube_joint] + 2];
  }

  double Reward(const mjModel&, const mjData& data) const override {
    const sim::TwoFingerGrasp::Contacts jaws = grasp_.Read(data);
    const double height = data.xpos[3 * cube_body_ + 2] - rest_z_;
    if (jaws.any() && !jaws.table && height >= lift_) return 4;  // held at the lift height
    return jaws.Stage();
  }
  double max_reward() const override { return 4; }

 private:
  double lift_;
  sim::TwoFingerGrasp grasp_;  // the cube, the table, the fixed and the moving jaw
  int cube_body_ = -1;
  double rest_z_ = 0;  // the cube centre's height in the keyframe
};

std::unique_ptr<sim::Task> CreateTask(const sim::TaskSpec& spec, const mjModel& model) {
  return std::make_unique<PickLift>(spec, model);
}

}  // namespace rsim::embodiments::so100_follower::pick_lift
