// PushT coverage: exact polygon intersection of two T's against poses computed by hand.
// T frame: bar x in [-60, 60], y in [0, 30]; stem x in [-15, 15], y in [30, 120]; area 6300.

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "embodiments/pusht/coverage.h"

namespace rsim::embodiments::pusht {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kTol = 1e-9;

// The pose of `relative` (given in the frame of `base`) in the world.
Pose2 Compose(const Pose2& base, const Pose2& relative) {
  const Point2 p = Transform(base, {relative.x, relative.y});
  return {p.x, p.y, base.theta + relative.theta};
}

TEST(PushtCoverageTest, IdenticalPoseCoversEverything) {
  EXPECT_NEAR(Coverage(kGoalPose, kGoalPose), 1.0, kTol);
  EXPECT_NEAR(Coverage({10, -20, 0}, {10, -20, 0}), 1.0, kTol);
  EXPECT_NEAR(Coverage({0, 0, 2.5}, {0, 0, 2.5}), 1.0, kTol);
}

TEST(PushtCoverageTest, TranslationsGiveHandComputedFractions) {
  const Pose2 goal{0, 0, 0};
  // Along x by 15: bars overlap 105 x 30, stems 15 x 90 -> 4500 / 6300.
  EXPECT_NEAR(Coverage({15, 0, 0}, goal), 4500.0 / 6300.0, kTol);
  // Along x by half the bar's length (60): bars overlap 60 x 30, stems not at all -> 2 / 7.
  EXPECT_NEAR(Coverage({60, 0, 0}, goal), 2.0 / 7.0, kTol);
  // Along x by the bar's length (120): the bars only touch -> 0.
  EXPECT_NEAR(Coverage({120, 0, 0}, goal), 0.0, kTol);
  // Along the stem by the bar's width (30): the block's bar covers 30 x 30 of the goal's stem and
  // its stem 30 x 60 of the goal's stem -> 2700 / 6300 = 3 / 7.
  EXPECT_NEAR(Coverage({0, 30, 0}, goal), 3.0 / 7.0, kTol);
}

TEST(PushtCoverageTest, HalfTurnAboutTheCentreOfMassGivesThreeSevenths) {
  // Turning by pi about (0, 45) maps (x, y) to (-x, 90 - y): the bar lands on y in [60, 90]
  // (30 x 30 over the goal's stem), the stem on y in [-30, 60] (30 x 30 over the goal's bar and
  // 30 x 30 over its stem) -> 2700 / 6300.
  const Pose2 half_turn{0, 90, kPi};
  EXPECT_NEAR(Coverage(half_turn, {0, 0, 0}), 3.0 / 7.0, kTol);
  // The same relative pose about the real goal.
  EXPECT_NEAR(Coverage(Compose(kGoalPose, half_turn), kGoalPose), 3.0 / 7.0, 1e-9);
  // About the middle of the T's extent (0, 60): (x, y) -> (-x, 120 - y): 900 + 900 + 1800.
  EXPECT_NEAR(Coverage({0, 120, kPi}, {0, 0, 0}), 4.0 / 7.0, kTol);
}

TEST(PushtCoverageTest, DisjointTsCoverNothing) {
  EXPECT_EQ(Coverage({400, 400, 0.3}, {100, 100, -1.0}), 0.0);
  EXPECT_EQ(Coverage({0, 0, 0}, {0, -200, 0}), 0.0);
  // Bar against bar, touching along an edge only.
  EXPECT_NEAR(Coverage({0, 0, kPi}, {0, 0, 0}), 0.0, kTol);
}

TEST(PushtCoverageTest, SymmetricAndInvariantUnderRigidMotions) {
  const std::vector<std::pair<Pose2, Pose2>> pairs = {
      {{250, 260, 0.7}, kGoalPose},
      {{240, 250, 1.2}, {256, 256, 0.2}},
      {{0, 0, 0.1}, {5, -7, -0.2}},
      {{30, 40, 3.0}, {20, 70, -2.9}},
  };
  const Pose2 motion{-37, 81, 0.9};
  for (const auto& [a, b] : pairs) {
    const double ab = Coverage(a, b);
    EXPECT_GT(ab, 0.0);
    EXPECT_LT(ab, 1.0);
    EXPECT_NEAR(ab, Coverage(b, a), 1e-9);  // equal areas: the overlap is shared
    EXPECT_NEAR(ab, Coverage(Compose(motion, a), Compose(motion, b)), 1e-9);
    EXPECT_NEAR(ab, Coverage(a, {b.x, b.y, b.theta + 2 * kPi}), 1e-9);
  }
  // The T is symmetric about its stem's axis: shifting left or right, or turning either way
  // about a point on that axis, loses the same area.
  EXPECT_NEAR(Coverage({7, 3, 0}, {0, 0, 0}), Coverage({-7, 3, 0}, {0, 0, 0}), 1e-9);
  const Pose2 goal{0, 0, 0};
  const Pose2 left = Compose({0, 45, 0.2}, {0, -45, 0});
  const Pose2 right = Compose({0, 45, -0.2}, {0, -45, 0});
  EXPECT_NEAR(Coverage(left, goal), Coverage(right, goal), 1e-9);
}

TEST(PushtCoverageTest, SmallErrorsLoseAreaSmoothly) {
  // One unit along x loses 1 x 30 of the bar and 1 x 90 of the stem.
  EXPECT_NEAR(Coverage({1, 0, 0}, {0, 0, 0}), 1.0 - 120.0 / 6300.0, kTol);
  double last = 1.0;
  for (double angle = 0.01; angle < 0.3; angle += 0.01) {
    const double c = Coverage(Compose({0, 45, angle}, {0, -45, 0}), {0, 0, 0});
    EXPECT_LT(c, last);
    last = c;
  }
}

TEST(PushtCoverageTest, ConvexClipperMatchesKnownAreas) {
  // A 2 x 2 square and the same square turned by 45 degrees: a regular octagon of area
  // 8 (sqrt 2 - 1).
  const std::vector<Point2> square = {{-1, -1}, {1, -1}, {1, 1}, {-1, 1}};
  const double r = std::sqrt(2.0);
  const std::vector<Point2> diamond = {{r, 0}, {0, r}, {-r, 0}, {0, -r}};
  EXPECT_NEAR(ConvexIntersectionArea(square, diamond), 8 * (std::sqrt(2.0) - 1), 1e-12);
  // Orientation does not matter.
  const std::vector<Point2> clockwise(square.rbegin(), square.rend());
  EXPECT_NEAR(ConvexIntersectionArea(clockwise, diamond), 8 * (std::sqrt(2.0) - 1), 1e-12);
  EXPECT_NEAR(ConvexIntersectionArea(square, {{0, 0}, {3, 0}, {3, 3}, {0, 3}}), 1.0, 1e-12);
  EXPECT_EQ(ConvexIntersectionArea(square, {{2, 2}, {3, 2}, {3, 3}}), 0.0);
}

TEST(PushtCoverageTest, RectanglesAndDistance) {
  const auto rects = TeeRectangles({0, 0, 0});
  const auto area = [](const Quad& q) { return SignedArea({q.begin(), q.end()}); };
  EXPECT_NEAR(area(rects[0]), 3600, kTol);
  EXPECT_NEAR(area(rects[1]), 2700, kTol);
  EXPECT_NEAR(kTeeArea, 6300, 0);
  EXPECT_EQ(DistanceToTee({0, 0, 0}, {0, 60}), 0.0);                    // inside the stem
  EXPECT_NEAR(DistanceToTee({0, 0, 0}, {0, -10}), 10.0, kTol);          // above the bar
  EXPECT_NEAR(DistanceToTee({0, 0, 0}, {30, 60}), 15.0, kTol);          // beside the stem
  EXPECT_NEAR(DistanceToTee({100, 0, kPi / 2}, {110, 0}), 10.0, kTol);  // off the turned bar
}

}  // namespace
}  // namespace rsim::embodiments::pusht
