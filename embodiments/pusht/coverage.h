#pragma once

// PushT geometry in PushT units (gym-pusht's 512 x 512 workspace, y pointing down the image):
// the T block as two rectangles, exact polygon intersection, and the coverage of the goal T
// that PushT scores (benchmarks.md section 1.2). Pure functions, no MuJoCo.
//
// A T in its own frame: the bar x in [-60, 60], y in [0, 30]; the stem x in [-15, 15],
// y in [30, 120]. A pose (x, y, theta) places that frame: world = (x, y) + R(theta) * local.
// The two rectangles of one T share only an edge, so a T's area is the sum of theirs (6300)
// and the area of T ∩ T' is the sum of the four rectangle-pair intersections.

#include <array>
#include <vector>

namespace rsim::embodiments::pusht {

struct Point2 {
  double x = 0, y = 0;
};

struct Pose2 {
  double x = 0, y = 0, theta = 0;
};

using Quad = std::array<Point2, 4>;  // counter-clockwise in a y-up frame (see TeeRectangles)

inline constexpr double kBarLength = 120, kBarWidth = 30;   // the bar: 120 x 30
inline constexpr double kStemWidth = 30, kStemLength = 90;  // the stem: 30 x 90
inline constexpr double kTeeArea = 120 * 30 + 30 * 90;      // 6300
inline constexpr double kSuccessCoverage = 0.95;            // gym-pusht's success threshold
// gym-pusht's goal pose, and the centre of mass of its block (the mean of the two rectangle
// centroids) in the T's own frame.
inline constexpr Pose2 kGoalPose{256, 256, 0.78539816339744831};
inline constexpr Point2 kTeeCentreOfMass{0, 45};

// Where `local` (a point in the T's frame) lies for a T at `pose`.
Point2 Transform(const Pose2& pose, const Point2& local);

// The bar (index 0) and the stem (index 1) of a T at `pose`, each with its corners in the
// same rotational order.
std::array<Quad, 2> TeeRectangles(const Pose2& pose);

// Signed area of a simple polygon (positive when its vertices turn counter-clockwise in a y-up
// frame); a polygon of fewer than 3 vertices has area 0.
double SignedArea(const std::vector<Point2>& polygon);

// Sutherland-Hodgman: `subject` clipped by the convex polygon `clip` (both convex, any
// orientation). Returns the intersection polygon (empty when they do not overlap).
std::vector<Point2> ClipConvex(const std::vector<Point2>& subject, const std::vector<Point2>& clip);

// The area of the intersection of two convex polygons.
double ConvexIntersectionArea(const std::vector<Point2>& a, const std::vector<Point2>& b);

// area(T at `block` ∩ T at `goal`) / area(T), in [0, 1]. Symmetric in its arguments.
double Coverage(const Pose2& block, const Pose2& goal = kGoalPose);

// The distance from `point` to the nearest point of the T at `pose`; 0 inside it.
double DistanceToTee(const Pose2& pose, const Point2& point);

}  // namespace rsim::embodiments::pusht
