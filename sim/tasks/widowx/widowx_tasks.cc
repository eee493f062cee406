#include "sim/tasks/widowx/widowx_tasks.h"

#include <cmath>
#include <string>

#include "manifest/error.h"
#include "sim/tasks/task_util.h"

namespace rsim::sim::tasks {
namespace {

double ObjectNumber(const TaskSpec& spec, const std::string& key) {
  if (!spec.objects.contains(key) || !spec.objects.at(key).is_number()) {
    throw Error(spec.file.string() + ": error: objects." + key +
                " is missing or not a number; expected metres");
  }
  return spec.objects.at(key).get<double>();
}

// Puts a free joint at (x, y) with yaw about z, keeping the keyframe's height.
void PlaceFlat(const mjModel& model, mjData& data, int joint, double x, double y, double yaw) {
  double* q = data.qpos + model.jnt_qposadr[joint];
  q[0] = x;
  q[1] = y;
  q[3] = std::cos(0.5 * yaw);
  q[4] = 0;
  q[5] = 0;
  q[6] = std::sin(0.5 * yaw);
}

class PutOnTowel : public Task {
 public:
  PutOnTowel(const TaskSpec& spec, const mjModel& model)
      : spec_(spec),
        key_(RequireKeyframe(model, spec)),
        spoon_joint_(RequireId(model, spec, mjOBJ_JOINT, "spoon_joint")),
        towel_joint_(RequireId(model, spec, mjOBJ_JOINT, "towel_joint")),
        spoon_geom_(RequireId(model, spec, mjOBJ_GEOM, "spoon")),
        towel_geom_(RequireId(model, spec, mjOBJ_GEOM, "towel")),
        spoon_body_(model.geom_bodyid[spoon_geom_]),
        towel_body_(model.geom_bodyid[towel_geom_]),
        spoon_({spoon_geom_}),
        towel_({towel_geom_}),
        table_({RequireId(model, spec, mjOBJ_GEOM, "table")}),
        left_(GeomsOfBodies(model, spec, {"wx250s/left_finger_link"})),
        right_(GeomsOfBodies(model, spec, {"wx250s/right_finger_link"})),
        spoon_x_(Range(spec, "spoon_x")),
        spoon_y_(Range(spec, "spoon_y")),
        spoon_yaw_(Range(spec, "spoon_yaw")),
        towel_x_(Range(spec, "towel_x")),
        towel_y_(Range(spec, "towel_y")),
        towel_yaw_(Range(spec, "towel_yaw")),
        tolerance_(ObjectNumber(spec, "rest_tolerance_m")),
        towel_half_x_(model.geom_size[3 * towel_geom_ + 0]),
        towel_half_y_(model.geom_size[3 * towel_geom_ + 1]),
        rest_above_towel_(model.geom_size[3 * towel_geom_ + 2] +
                          model.geom_size[3 * spoon_geom_ + 2]) {
    if (model.geom_type[spoon_geom_] != mjGEOM_BOX || model.geom_type[towel_geom_] != mjGEOM_BOX) {
      throw Error(spec.file.string() + ": error: task '" + spec.name +
                  "' needs box geoms 'spoon' and 'towel' in " + spec.scene_xml.string());
    }
  }

  void Reset(const mjModel& model, mjData& data, std::uint64_t seed) const override {
    ResetToKeyframe(model, data, key_);
    SeededUniform random(seed);
    const double sx = random.In(spoon_x_.first, spoon_x_.second);
    const double sy = random.In(spoon_y_.first, spoon_y_.second);
    const double syaw = random.In(spoon_yaw_.first, spoon_yaw_.second);
    const double tx = random.In(towel_x_.first, towel_x_.second);
    const double ty = random.In(towel_y_.first, towel_y_.second);
    const double tyaw = random.In(towel_yaw_.first, towel_yaw_.second);
    PlaceFlat(model, data, spoon_joint_, sx, sy, syaw);
    PlaceFlat(model, data, towel_joint_, tx, ty, tyaw);
    Forward(model, data);
  }

  double Reward(const mjModel&, const mjData& data) const override {
    const bool left = InContact(data, spoon_, left_);
    const bool right = InContact(data, spoon_, right_);
    const bool table = InContact(data, spoon_, table_);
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
    if (!InContact(data, spoon_, towel_)) return false;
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

  TaskSpec spec_;
  int key_;
  int spoon_joint_, towel_joint_, spoon_geom_, towel_geom_, spoon_body_, towel_body_;
  std::set<int> spoon_, towel_, table_, left_, right_;
  std::pair<double, double> spoon_x_, spoon_y_, spoon_yaw_, towel_x_, towel_y_, towel_yaw_;
  double tolerance_;
  double towel_half_x_, towel_half_y_, rest_above_towel_;
};

}  // namespace

std::unique_ptr<Task> CreateWidowxPutOnTowel(const TaskSpec& spec, const mjModel& model) {
  return std::make_unique<PutOnTowel>(spec, model);
}

}  // namespace rsim::sim::tasks
