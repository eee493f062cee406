#include "policies/scripted/trajectory.h"

#include <algorithm>
#include <cmath>

#include <mujoco/mujoco.h>

namespace rsim::policies::scripted {

Vec3 operator+(const Vec3& a, const Vec3& b) { return {a[0] + b[0], a[1] + b[1], a[2] + b[2]}; }
Vec3 operator-(const Vec3& a, const Vec3& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
Vec3 operator*(double s, const Vec3& a) { return {s * a[0], s * a[1], s * a[2]}; }
double Dot(const Vec3& a, const Vec3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
double Norm(const Vec3& a) { return std::sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]); }
Vec3 Cross(const Vec3& a, const Vec3& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}

Quat QuatFromAxes(const Vec3& x, const Vec3& y) {
  const Vec3 z = Cross(x, y);
  const double mat[9] = {x[0], y[0], z[0], x[1], y[1], z[1], x[2], y[2], z[2]};
  Quat q;
  mju_mat2Quat(q.data(), mat);
  return q;
}

Quat Slerp(const Quat& a, const Quat& b, double t) {
  double velocity[3];
  mju_subQuat(velocity, b.data(), a.data());  // a * exp(velocity) = b
  Quat q = a;
  mju_quatIntegrate(q.data(), velocity, t);
  return q;
}

double MoveToward(Vec3& point, const Vec3& target, double max_step) {
  const Vec3 step = target - point;
  const double distance = Norm(step);
  const double scale = distance > max_step ? max_step / distance : 1.0;
  for (int k = 0; k < 3; ++k) point[k] += scale * step[k];
  return distance;
}

std::size_t Trajectory::To(double time, std::optional<Vec3> pos, std::optional<Quat> quat,
                           std::optional<double> gripper) {
  Point point = points_.back();
  point.time = std::max(time, point.time);
  if (pos) point.pose.pos = *pos;
  if (quat) point.pose.quat = *quat;
  if (gripper) point.pose.gripper = *gripper;
  points_.push_back(point);
  return points_.size() - 1;
}

void Trajectory::Pick(const PickTimes& times, const Vec3& at, double hover, double lift,
                      const Quat& grasp, double open, double closed) {
  const Vec3 above = {at[0], at[1], at[2] + hover};
  const Vec3 lifted = {at[0], at[1], at[2] + lift};
  To(times.above, above, grasp, open);
  To(times.at, at, grasp, open);
  To(times.closed, at, grasp, closed);
  To(times.held, at, grasp, closed);
  To(times.lifted, lifted, grasp, closed);
}

EePose Trajectory::At(double time) const {
  if (time <= points_.front().time) return points_.front().pose;
  for (std::size_t i = 1; i < points_.size(); ++i) {
    const Point& b = points_[i];
    if (time > b.time) continue;
    const Point& a = points_[i - 1];
    const double span = b.time - a.time;
    const double s = span > 0 ? (time - a.time) / span : 1.0;
    EePose pose;
    pose.pos = a.pose.pos + s * (b.pose.pos - a.pose.pos);
    pose.quat = Slerp(a.pose.quat, b.pose.quat, s);
    pose.gripper = a.pose.gripper + s * (b.pose.gripper - a.pose.gripper);
    return pose;
  }
  return points_.back().pose;
}

}  // namespace rsim::policies::scripted
