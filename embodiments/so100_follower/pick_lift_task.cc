// Lift the cube by objects.lift_height_m with the SO-100 follower. Reward stages: 1 one jaw
// touches the cube; 2 both do; 3 both, off the table; 4 held (a jaw in contact, off the table) at
// least the lift height above its rest height.

#include "sim/scene_task.h"

namespace rsim::embodiments::so100_follower::pick_lift {
namespace {

class PickLift : public sim::SceneTask {
 public:
  PickLift(const sim::TaskSpec& spec, const mjModel& model)
      : SceneTask(spec, model),
        cube_({Require(model, mjOBJ_GEOM, "cube")}),
        table_({Require(model, mjOBJ_GEOM, "table")}),
        fixed_jaw_(Geoms(model, {"Fixed_Jaw"})),
        moving_jaw_(Geoms(model, {"Moving_Jaw"})),
        lift_(spec.ObjectNumber("/lift_height_m")) {
    const int cube_joint = PlaceFreeJoint(model, "cube_joint", "cube_x", "cube_y", "cube_yaw");
    cube_body_ = model.jnt_bodyid[cube_joint];
    rest_z_ = model.key_qpos[key() * model.nq + model.jnt_qposadr[cube_joint] + 2];
  }

  double Reward(const mjModel&, const mjData& data) const override {
    const bool fixed = sim::InContact(data, cube_, fixed_jaw_);
    const bool moving = sim::InContact(data, cube_, moving_jaw_);
    const bool table = sim::InContact(data, cube_, table_);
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
  std::set<int> cube_, table_, fixed_jaw_, moving_jaw_;
  double lift_;
  int cube_body_ = -1;
  double rest_z_ = 0;  // the cube centre's height in the keyframe
};

}  // namespace

std::unique_ptr<sim::Task> CreateTask(const sim::TaskSpec& spec, const mjModel& model) {
  return std::make_unique<PickLift>(spec, model);
}

}  // namespace rsim::embodiments::so100_follower::pick_lift
