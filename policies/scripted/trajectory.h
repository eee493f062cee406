#pragma once

// Timed end-effector waypoints for scripted experts: position, orientation and gripper opening,
// interpolated linearly in position and opening and along the shortest arc in orientation, held
// before the first waypoint and after the last. Times are seconds since the expert's first
// action. One helper for every expert that plans waypoints (ALOHA's, the Panda's, the SO-100's
// and the WidowX's).

#include <array>
#include <cstddef>
#include <optional>
#include <vector>

namespace rsim::policies::scripted {

using Vec3 = std::array<double, 3>;
using Quat = std::array<double, 4>;  // MuJoCo order (w, x, y, z)

Vec3 operator+(const Vec3& a, const Vec3& b);
Vec3 operator-(const Vec3& a, const Vec3& b);
Vec3 operator*(double s, const Vec3& a);
double Dot(const Vec3& a, const Vec3& b);
double Norm(const Vec3& a);
Vec3 Cross(const Vec3& a, const Vec3& b);

// The orientation whose x and y axes are `x` and `y` (orthonormal) in world coordinates.
Quat QuatFromAxes(const Vec3& x, const Vec3& y);

// Shortest-arc interpolation from a (t = 0) to b (t = 1), through MuJoCo's quaternion algebra.
Quat Slerp(const Quat& a, const Quat& b, double t);

// Moves `point` towards `target` by at most `max_step` (a bounded-speed command: max speed
// times the control period). Returns the distance to `target` before the move.
double MoveToward(Vec3& point, const Vec3& target, double max_step);

// One end-effector target: site position, orientation and opening (the expert's gripper units:
// normalised for most, joint radians for the SO-100's jaw).
struct EePose {
  Vec3 pos{};
  Quat quat{1, 0, 0, 0};
  double gripper = 0;
};

class Trajectory {
 public:
  // Starts over at time 0 with `pose`.
  void Start(const EePose& pose) { points_.assign(1, {0.0, pose}); }

  // Appends a waypoint at `time` (held at the last one's time if earlier); unset fields keep the
  // previous waypoint's values. Returns its index, for closed-loop edits through pose().
  std::size_t To(double time, std::optional<Vec3> pos = {}, std::optional<Quat> quat = {},
                 std::optional<double> gripper = {});

  // A top-down pick in five waypoints, all with orientation `grasp`: over `at` (`hover` higher,
  // open) by times.above, down to `at` by times.at, closed by times.closed, held until
  // times.held, and up by `lift` by times.lifted.
  struct PickTimes {
    double above, at, closed, held, lifted;
  };
  void Pick(const PickTimes& times, const Vec3& at, double hover, double lift, const Quat& grasp,
            double open, double closed);

  std::size_t size() const { return points_.size(); }
  EePose& pose(std::size_t i) { return points_[i].pose; }
  const EePose& pose(std::size_t i) const { return points_[i].pose; }
  double time(std::size_t i) const { return points_[i].time; }

  // The pose at `time`.
  EePose At(double time) const;

 private:
  struct Point {
    double time = 0;
    EePose pose;
  };
  std::vector<Point> points_;
};

}  // namespace rsim::policies::scripted
