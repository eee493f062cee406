#include <cmath>

#include "core/error.h"
#include "embodiments/pusht/pusht.h"

namespace rsim::embodiments::pusht {

Pose2 PushtFromWorld(double x, double y, double theta) {
  return {x / kPushtMetresPerUnit, kPushtWorkspace - y / kPushtMetresPerUnit, -theta};
}

void WorldFromPusht(const Pose2& pose, double& x, double& y, double& theta) {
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

Point2 PushtLayout::Pusher(const mjData& data) const {
  const Pose2 p = PushtFromWorld(data.qpos[pusher_x_], data.qpos[pusher_y_], 0);
  return {p.x, p.y};
}

// The hinge turns the body frame about the anchor c, so the T's origin is at
// frame + c - R(phi) c, where frame = frame_zero + slide qpos.
Pose2 PushtLayout::Block(const mjData& data) const {
  const double phi = data.qpos[block_theta_];
  const double c = std::cos(phi), s = std::sin(phi);
  const double x = frame_zero_.x + data.qpos[block_x_] + hinge_.x - (c * hinge_.x - s * hinge_.y);
  const double y = frame_zero_.y + data.qpos[block_y_] + hinge_.y - (s * hinge_.x + c * hinge_.y);
  return PushtFromWorld(x, y, phi);
}

void PushtLayout::SetBlock(mjData& data, const Pose2& pose) const {
  double x, y, phi;
  WorldFromPusht(pose, x, y, phi);
  const double c = std::cos(phi), s = std::sin(phi);
  data.qpos[block_x_] = x - hinge_.x + (c * hinge_.x - s * hinge_.y) - frame_zero_.x;
  data.qpos[block_y_] = y - hinge_.y + (s * hinge_.x + c * hinge_.y) - frame_zero_.y;
  data.qpos[block_theta_] = phi;
}

void PushtLayout::SetPusher(mjData& data, const Point2& position) const {
  double x, y, unused;
  WorldFromPusht({position.x, position.y, 0}, x, y, unused);
  data.qpos[pusher_x_] = x;
  data.qpos[pusher_y_] = y;
}

}  // namespace rsim::embodiments::pusht
