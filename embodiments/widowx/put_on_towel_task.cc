// Put the spoon on the towel (Bridge / SimplerEnv) with the WidowX 250. Reward stages: 1 a finger
// touches the spoon; 2 both do; 3 both, off the table; 4 released (no finger contact) on the
// towel: its centre inside the towel's rectangle, touching it, at most objects.rest_tolerance_m
// above its resting height on the towel.

#include <cmath>

#include "core/error.h"
#include "sim/scene_task.h"

namespace rsim::embodiments::widowx::put_on_towel {
namespace {

class PutOnTowel : public sim::SceneTask {
 public:
  PutOnTowel(const sim::TaskSpec& spec, const mjModel& model)
      : SceneTask(spec, model),
        spoon_geom_(Require(model, mjOBJ_GEOM, "spoon")),
        towel_geom_(Require(model, mjOBJ_GEOM, "towel")),
        spoon_body_(model.geom_bodyid[spoon_geom_]),
        towel_body_(model.geom_bodyid[towel_geom_]),
        spoon_({spoon_geom_}),
        towel_({towel_geom_}),
        table_({Require(model, mjOBJ_GEOM, "table")}),
        left_(Geoms(model, {"wx250s/left_finger_link"})),
        right_(Geoms(model, {"wx250s/right_finger_link"})),
        tolerance_(spec.ObjectNumber("/rest_tolerance_m")),
        towel_half_x_(model.geom_size[3 * towel_geom_ + 0]),
        towel_half_y_(model.geom_size[3 * towel_geom_ + 1]),
        rest_above_towel_(model.geom_size[3 * towel_geom_ + 2] +
                          model.geom_size[3 * spoon_geom_ + 2]) {
    if (model.geom_type[spoon_geom_] != mjGEOM_BOX || model.geom_type[towel_geom_] != mjGEOM_BOX) {
      throw Error(spec.file.string() + ": error: task '" + spec.name +
                  "' needs box geoms 'spoon' and 'towel' in " + spec.scene_xml.string());
    }
    PlaceFreeJoint(model, "spoon_joint", "spoon_x", "spoon_y", "spoon_yaw");
    PlaceFreeJoint(model, "towel_joint", "towel_x", "towel_y", "towel_yaw");
  }

  double Reward(const mjModel&, const mjData& data) const override {
    const bool left = sim::InContact(data, spoon_, left_);
    const bool right = sim::InContact(data, spoon_, right_);
    const bool table = sim::InContact(data, spoon_, table_);
    double reward = 0;
    if (left || right) reward = 1;
    if (left && right) reward = 2;
    if (left && right && !table) reward = 3;
    if (!left && !right && OnTowel(data)) reward = 4;
    return reward;
  }
  double max_reward() const override { return 4; }

 private:
  // The spoon's centre inside the towel's rectangle, touching the towel, and no higher than its
  // resting height on the towel top plus the tolerance.
  bool OnTowel(const mjData& data) const {
    if (!sim::InContact(data, spoon_, towel_)) return false;
    const double* spoon = data.xpos + 3 * spoon_body_;
    const double* towel = data.xpos + 3 * towel_body_;
    const double* r = data.xmat + 9 * towel_body_;  // towel axes are the columns
    const double d[3] = {spoon[0] - towel[0], spoon[1] - towel[1], spoon[2] - towel[2]};
    const double local_x = r[0] * d[0] + r[3] * d[1] + r[6] * d[2];
    const double local_y = r[1] * d[0] + r[4] * d[1] + r[7] * d[2];
    const double local_z = r[2] * d[0] + r[5] * d[1] + r[8] * d[2];
    return std::abs(local_x) <= towel_half_x_ && std::abs(local_y) <= towel_half_y_ &&
           local_z <= rest_above_towel_ + tolerance_;
  }

  int spoon_geom_, towel_geom_, spoon_body_, towel_body_;
  std::set<int> spoon_, towel_, table_, left_, right_;
  double tolerance_;
  double towel_half_x_, towel_half_y_, rest_above_towel_;
};

}  // namespace

std::unique_ptr<sim::Task> CreateTask(const sim::TaskSpec& spec, const mjModel& model) {
  return std::make_unique<PutOnTowel>(spec, model);
}

}  // namespace rsim::embodiments::widowx::put_on_towel
