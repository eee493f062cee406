// ALOHA transfer-cube (ACT; benchmarks.md §1.1): the right arm picks the cube and hands it to the
// left gripper. Reward stages read from contacts: 1 the right gripper touches the cube; 2 and the
// cube is off the table; 3 the left gripper touches it; 4 the left gripper holds it off the table.

#include "embodiments/aloha/fingers.h"
#include "sim/scene_task.h"

namespace rsim::embodiments::aloha::transfer_cube {
class TransferCube : public sim::SceneTask {
 public:
  TransferCube(const sim::TaskSpec& spec, const mjModel& model)
      : SceneTask(spec, model),
        left_(Geoms(model, kLeftFingers)),
        right_(Geoms(model, kRightFingers)),
        cube_({Require(model, mjOBJ_GEOM, "cube")}),
        table_({Require(model, mjOBJ_GEOM, "table")}) {
    PlaceFreeJoint(model, "cube_joint", "cube_x", "cube_y");
  }

  double Reward(const mjModel&, const mjData& data) const override {
    const bool right = sim::InContact(data, cube_, right_);
    const bool left = sim::InContact(data, cube_, left_);
    const bool table = sim::InContact(data, cube_, table_);
    double reward = 0;
    if (right) reward = 1;
    if (right && !table) reward = 2;
    if (left) reward = 3;
    if (left && !table) reward = 4;
    return reward;
  }
  double max_reward() const override { return 4; }

 private:
  std::set<int> left_, right_, cube_, table_;
};

std::unique_ptr<sim::Task> CreateTask(const sim::TaskSpec& spec, const mjModel& model) {
  return std::make_unique<TransferCube>(spec, model);
}

}  // namespace rsim::embodiments::aloha::transfer_cube
