#include "embodiments/pusht/coverage.h"

#include <algorithm>
#include <cmath>

namespace rsim::embodiments::pusht {
namespace {

double Cross(const Point2& o, const Point2& a, const Point2& b) {
  return (a.x - o.x) * (b.y - o.y) - (a.y - o.y) * (b.x - o.x);
}

// Where segment p-q crosses the line through a-b (p and q on opposite sides of it).
Point2 LineIntersection(const Point2& p, const Point2& q, const Point2& a, const Point2& b) {
  const double dp = Cross(a, b, p);
  const double dq = Cross(a, b, q);
  const double t = dp / (dp - dq);
  return {p.x + t * (q.x - p.x), p.y + t * (q.y - p.y)};
}

std::vector<Point2> ToVector(const Quad& quad) { return {quad.begin(), quad.end()}; }

// Distance from `p` to the segment a-b.
double SegmentDistance(const Point2& p, const Point2& a, const Point2& b) {
  const double dx = b.x - a.x, dy = b.y - a.y;
  const double len2 = dx * dx + dy * dy;
  double t = len2 > 0 ? ((p.x - a.x) * dx + (p.y - a.y) * dy) / len2 : 0;
  t = std::clamp(t, 0.0, 1.0);
  return std::hypot(p.x - (a.x + t * dx), p.y - (a.y + t * dy));
}

}  // namespace

Point2 Transform(const Pose2& pose, const Point2& local) {
  const double c = std::cos(pose.theta), s = std::sin(pose.theta);
  return {pose.x + c * local.x - s * local.y, pose.y + s * local.x + c * local.y};
}

std::array<Quad, 2> TeeRectangles(const Pose2& pose) {
  const double bar = kBarLength / 2, stem = kStemWidth / 2;
  const double bar_end = kBarWidth, stem_end = kBarWidth + kStemLength;
  const Quad bar_local = {Point2{-bar, 0}, Point2{bar, 0}, Point2{bar, bar_end},
                          Point2{-bar, bar_end}};
  const Quad stem_local = {Point2{-stem, bar_end}, Point2{stem, bar_end}, Point2{stem, stem_end},
                           Point2{-stem, stem_end}};
  std::array<Quad, 2> out;
  for (int i = 0; i < 4; ++i) {
    out[0][i] = Transform(pose, bar_local[i]);
    out[1][i] = Transform(pose, stem_local[i]);
  }
  return out;
}

double SignedArea(const std::vector<Point2>& polygon) {
  const std::size_t n = polygon.size();
  if (n < 3) return 0;
  double twice = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const Point2& a = polygon[i];
    const Point2& b = polygon[(i + 1) % n];
    twice += a.x * b.y - b.x * a.y;
  }
  return twice / 2;
}

std::vector<Point2> ClipConvex(const std::vector<Point2>& subject,
                               const std::vector<Point2>& clip) {
  if (subject.size() < 3 || clip.size() < 3) return {};
  // Keep the side of each clip edge that holds the clip polygon's interior.
  const double orientation = SignedArea(clip) >= 0 ? 1.0 : -1.0;
  std::vector<Point2> output = subject;
  std::vector<Point2> input;
  for (std::size_t e = 0; e < clip.size() && !output.empty(); ++e) {
    const Point2& a = clip[e];
    const Point2& b = clip[(e + 1) % clip.size()];
    input.swap(output);
    output.clear();
    for (std::size_t i = 0; i < input.size(); ++i) {
      const Point2& p = input[i];
      const Point2& q = input[(i + 1) % input.size()];
      const bool p_in = orientation * Cross(a, b, p) >= 0;
      const bool q_in = orientation * Cross(a, b, q) >= 0;
      if (p_in) output.push_back(p);
      if (p_in != q_in) output.push_back(LineIntersection(p, q, a, b));
    }
  }
  return output;
}

double ConvexIntersectionArea(const std::vector<Point2>& a, const std::vector<Point2>& b) {
  return std::abs(SignedArea(ClipConvex(a, b)));
}

double Coverage(const Pose2& block, const Pose2& goal) {
  const auto block_rects = TeeRectangles(block);
  const auto goal_rects = TeeRectangles(goal);
  double overlap = 0;
  for (const Quad& b : block_rects) {
    for (const Quad& g : goal_rects) overlap += ConvexIntersectionArea(ToVector(b), ToVector(g));
  }
  return std::clamp(overlap / kTeeArea, 0.0, 1.0);
}

double DistanceToTee(const Pose2& pose, const Point2& point) {
  // In the T's frame the rectangles are axis-aligned.
  const double dx = point.x - pose.x, dy = point.y - pose.y;
  const double c = std::cos(pose.theta), s = std::sin(pose.theta);
  const Point2 local{c * dx + s * dy, -s * dx + c * dy};
  double best = 1e300;
  for (const Quad& quad : TeeRectangles(Pose2{})) {
    const double x0 = quad[0].x, x1 = quad[1].x, y0 = quad[0].y, y1 = quad[2].y;
    if (local.x >= x0 && local.x <= x1 && local.y >= y0 && local.y <= y1) return 0;
    for (int i = 0; i < 4; ++i) {
      best = std::min(best, SegmentDistance(local, quad[i], quad[(i + 1) % 4]));
    }
  }
  return best;
}

}  // namespace rsim::embodiments::pusht
