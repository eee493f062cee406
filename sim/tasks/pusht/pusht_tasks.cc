#include "sim/tasks/pusht/pusht_tasks.h"

#include <cmath>

#include "manifest/error.h"
#include "sim/tasks/task_util.h"

namespace rsim::sim::tasks {

pusht::Pose2 PushtFromWorld(double x, double y, double theta) {
  return {x / kPushtMetresPerUnit, kPushtWorkspace - y / kPushtMetresPerUnit, -theta};
}

void WorldFromPusht(const pusht::Pose2& pose, double& x, double& y, double& theta) {
  x = pose.x * kPushtMetresPerUnit;
  y = (kPushtWorkspace - pose.y) * kPushtMetresPerUnit;
  theta = -pose.theta;
}

namespace {

int Require(const mjModel& model, const std::string& scene, int type, const char* name) {
  const int id = mj_name2id(&model, type, name);
  if (id < 0) {
    throw Error(scene + ": error: the PushT scene needs " + mju_type2Str(type) + " '" + name + "'");
  }
  return id;
}

}  // namespace

PushtLayout::PushtLayout(const mjModel& model, const std::string& scene) {
  const auto qpos = [&](const char* name) {
    return model.jnt_qposadr[Require(model, scene, mjOBJ_JOINT, name)];
  };
  pusher_x_ = qpos("pusher_x");
  pusher_y_ = qpos("pusher_y");
  block_x_ = qpos("block_x");
  block_y_ = qpos("block_y");
  block_theta_ = qpos("block_theta");
  const int theta_joint = Require(model, scene, mjOBJ_JOINT, "block_theta");
  hinge_ = {model.jnt_pos[3 * theta_joint], model.jnt_pos[3 * theta_joint + 1]};
  const int block = Require(model, scene, mjOBJ_BODY, "block");
  // Slide joints: the body frame is body_pos + (qpos - ref) along each axis (x, then y).
  frame_zero_ = {model.body_pos[3 * block] - model.qpos0[block_x_],
                 model.body_pos[3 * block + 1] - model.qpos0[block_y_]};
  // The goal marker is a static body on the world turned about z only.
  const int goal = Require(model, scene, mjOBJ_BODY, "goal");
  const mjtNum* p = model.body_pos + 3 * goal;
  const mjtNum* q = model.body_quat + 4 * goal;
  goal_ = PushtFromWorld(p[0], p[1], 2 * std::atan2(q[3], q[0]));
}

pusht::Point2 PushtLayout::Pusher(const mjData& data) const {
  const pusht::Pose2 p = PushtFromWorld(data.qpos[pusher_x_], data.qpos[pusher_y_], 0);
  return {p.x, p.y};
}

// The hinge turns the body frame about the anchor c, so the T's origin is at
// frame + c - R(phi) c, where frame = frame_zero + slide qpos.
pusht::Pose2 PushtLayout::Block(const mjData& data) const {
  const double phi = data.qpos[block_theta_];
  const double c = std::cos(phi), s = std::sin(phi);
  const double x = frame_zero_.x + data.qpos[block_x_] + hinge_.x - (c * hinge_.x - s * hinge_.y);
  const double y = frame_zero_.y + data.qpos[block_y_] + hinge_.y - (s * hinge_.x + c * hinge_.y);
  return PushtFromWorld(x, y, phi);
}

void PushtLayout::SetBlock(mjData& data, const pusht::Pose2& pose) const {
  double x, y, phi;
  WorldFromPusht(pose, x, y, phi);
  const double c = std::cos(phi), s = std::sin(phi);
  data.qpos[block_x_] = x - hinge_.x + (c * hinge_.x - s * hinge_.y) - frame_zero_.x;
  data.qpos[block_y_] = y - hinge_.y + (s * hinge_.x + c * hinge_.y) - frame_zero_.y;
  data.qpos[block_theta_] = phi;
}

void PushtLayout::SetPusher(mjData& data, const pusht::Point2& position) const {
  double x, y, unused;
  WorldFromPusht({position.x, position.y, 0}, x, y, unused);
  data.qpos[pusher_x_] = x;
  data.qpos[pusher_y_] = y;
}

namespace {

constexpr double kPusherRadius = 15;  // units
constexpr double kPusherClearance = 2;

// An integer in [lo, hi), like numpy's randint(lo, hi).
double RandInt(SeededUniform& random, const std::pair<double, double>& range) {
  return std::floor(random.In(range.first, range.second));
}

// A standard normal draw (Box-Muller; 1 - u keeps the log finite).
double Normal(SeededUniform& random) {
  const double u1 = random.Next();
  const double u2 = random.Next();
  return std::sqrt(-2.0 * std::log(1.0 - u1)) * std::cos(2.0 * M_PI * u2);
}

class PushT : public Task {
 public:
  PushT(const TaskSpec& spec, const mjModel& model)
      : spec_(spec),
        key_(RequireKeyframe(model, spec)),
        layout_(model, spec.scene_xml.string()),
        act_x_(RequireId(model, spec, mjOBJ_ACTUATOR, "pusher_x")),
        act_y_(RequireId(model, spec, mjOBJ_ACTUATOR, "pusher_y")),
        pusher_x_(Range(spec, "pusher_x")),
        pusher_y_(Range(spec, "pusher_y")),
        block_x_(Range(spec, "block_x")),
        block_y_(Range(spec, "block_y")),
        angle_normal_(Range(spec, "block_angle_normal")) {}

  void Reset(const mjModel& model, mjData& data, std::uint64_t seed) const override {
    ResetToKeyframe(model, data, key_);
    SeededUniform random(seed);
    pusht::Point2 pusher{RandInt(random, pusher_x_), RandInt(random, pusher_y_)};
    const pusht::Pose2 block{RandInt(random, block_x_), RandInt(random, block_y_),
                             angle_normal_.first + angle_normal_.second * Normal(random)};
    for (int tries = 0;
         tries < 100 && pusht::DistanceToTee(block, pusher) < kPusherRadius + kPusherClearance;
         ++tries) {
      pusher = {RandInt(random, pusher_x_), RandInt(random, pusher_y_)};
    }
    layout_.SetBlock(data, block);
    layout_.SetPusher(data, pusher);
    double x, y, unused;
    WorldFromPusht({pusher.x, pusher.y, 0}, x, y, unused);
    data.ctrl[act_x_] = x;  // the servos hold the pusher where it starts
    data.ctrl[act_y_] = y;
    Forward(model, data);
  }

  double Reward(const mjModel&, const mjData& data) const override {
    return pusht::Coverage(layout_.Block(data), layout_.goal());
  }
  double max_reward() const override { return 1; }
  double SuccessThreshold() const override { return pusht::kSuccessCoverage; }

 private:
  TaskSpec spec_;
  int key_;
  PushtLayout layout_;
  int act_x_, act_y_;
  std::pair<double, double> pusher_x_, pusher_y_, block_x_, block_y_;
  std::pair<double, double> angle_normal_;  // mean, standard deviation
};

}  // namespace

std::unique_ptr<Task> CreatePushtPushT(const TaskSpec& spec, const mjModel& model) {
  return std::make_unique<PushT>(spec, model);
}

}  // namespace rsim::sim::tasks
