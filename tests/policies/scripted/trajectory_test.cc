// Timed waypoints (policies/scripted/trajectory.h): held before the first and after the last,
// linear in position and opening between them, along the shortest arc in orientation; and the
// bounded-speed step every closed-loop expert moves its command with.

#include "policies/scripted/trajectory.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace rsim::policies::scripted {
namespace {

Quat AboutZ(double angle) { return {std::cos(angle / 2), 0, 0, std::sin(angle / 2)}; }

TEST(TrajectoryTest, HeldOutsideAndInterpolatedInside) {
  Trajectory t;
  t.Start({{0, 0, 0}, AboutZ(0), 1.0});
  t.To(2.0, Vec3{1, 2, 0}, AboutZ(std::numbers::pi / 2), 0.0);
  EXPECT_EQ(t.At(-1.0).pos, (Vec3{0, 0, 0}));
  EXPECT_EQ(t.At(5.0).pos, (Vec3{1, 2, 0}));
  const EePose half = t.At(1.0);
  EXPECT_DOUBLE_EQ(half.pos[0], 0.5);
  EXPECT_DOUBLE_EQ(half.pos[1], 1.0);
  EXPECT_DOUBLE_EQ(half.gripper, 0.5);
  const Quat q = AboutZ(std::numbers::pi / 4);
  for (int k = 0; k < 4; ++k) EXPECT_NEAR(half.quat[k], q[k], 1e-12);
}

TEST(TrajectoryTest, UnsetFieldsKeepThePreviousWaypointsAndTimeNeverGoesBack) {
  Trajectory t;
  t.Start({{0, 0, 1}, AboutZ(0.3), 0.7});
  const std::size_t i = t.To(1.0, {}, {}, 0.0);  // close, in place
  t.To(0.5, Vec3{1, 0, 1});                      // an earlier time is held at 1.0
  EXPECT_EQ(t.pose(i).pos, (Vec3{0, 0, 1}));
  EXPECT_EQ(t.pose(i).quat, AboutZ(0.3));
  EXPECT_EQ(t.time(2), 1.0);
  t.pose(i).pos = {0, 0, 2};  // a closed-loop edit moves the waypoint
  EXPECT_EQ(t.At(0.5).pos, (Vec3{0, 0, 1.5}));
}

TEST(MoveTowardTest, StepsAtMostTheLimitAndLandsWhenClose) {
  Vec3 point{0, 0, 0};
  EXPECT_DOUBLE_EQ(MoveToward(point, {3, 4, 0}, 1.0), 5.0);
  EXPECT_DOUBLE_EQ(point[0], 0.6);
  EXPECT_DOUBLE_EQ(point[1], 0.8);
  MoveToward(point, {0.6, 0.9, 0}, 1.0);
  EXPECT_EQ(point, (Vec3{0.6, 0.9, 0}));
}

TEST(GeometryTest, QuatFromAxesIsTheFrameOfItsAxes) {
  // x along world y, y along world -x: a quarter turn about z.
  const Quat q = QuatFromAxes({0, 1, 0}, {-1, 0, 0});
  const Quat want = AboutZ(std::numbers::pi / 2);
  for (int k = 0; k < 4; ++k) EXPECT_NEAR(q[k], want[k], 1e-12);
  EXPECT_EQ(Cross({1, 0, 0}, {0, 1, 0}), (Vec3{0, 0, 1}));
  EXPECT_DOUBLE_EQ(Norm({3, 4, 12}), 13.0);
}

}  // namespace
}  // namespace rsim::policies::scripted
