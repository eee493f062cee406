// Put the spoon on the towel (Bridge / SimplerEnv) with the WidowX 250. Reward stages: 1 a finger
// touches the spoon; 2 both do; 3 both, off the table; 4 released (no finger contact) on the
// towel: its centre inside the towel's rectangle, touching it, at most objects.rest_tolerance_m
// above its resting height on the towel.

#include <cmath>

#include "core/error.h"
#include "sim/scene_task.h"

namespace rsim::embodiments::widowx::put_on_towel {
class PutOnTowel : public sim::SceneTask {
 public:
  PutOnTowel(const sim::TaskSpec& spec, const mjModel& model)
      : SceneTask(spec, model),
        spoon_geom_(Require(model, mjOBJ_GEOM, "spoon")),
        towel_geom_(Require(model, mjOBJ_GEOM, "towel")),
        spoon_body_(model.geom_bodyid[spoon_geom_]),
        towel_body_(model.geom_bodyid[towel_geom_]),
        grasp_(model, spec, "spoon", "table", "wx250s/left_finger_link",
               "wx250s/right_finger_link"),
        towel_({towel_geom_}),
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
    const sim::TwoFingerGrasp::Contacts fingers = grasp_.Read(data);
    if (!fingers.any() && OnTowel(data)) return 4;  // released on the towel
    return fingers.Stage();
  }
  double max_reward() const override { return 4; }

 private:
  // The spoon's centre inside the towel's rectangle, touching the towel, and no higher than its
  // resting height on the towel top plus the tolerance.
  bool OnTowel(const mjData& data) const {
    if (!sim::InContact(data, grasp_.object(), towel_)) return false;
    double local[3];
    sim::PositionInFrame(data, spoon_body_, towel_body_, local);
    return std::abs(local[0]) <= towel_half_x_ && std::abs(local[1]) <= towel_half_y_ &&
           local[2] <= rest_above_towel_ + tolerance_;
  }

  int spoon_geom_, towel_geom_, spoon_body_, towel_body_;
  sim::TwoFingerGrasp grasp_;  // the spoon, the table, the left and the right finger
  std::set<int> towel_;
  double tolerance_;
  double towel_half_x_, towel_half_y_, rest_above_towel_;
};

std::unique_ptr<sim::Task> CreateTask(const sim::TaskSpec& spec, const mjModel& model) {
  return std::make_unique<PutOnTowel>(spec, model);
}

}  // namespace rsim::embodiments::widowx::put_on_towel
