// The PushT expert: a push planner on copies of the simulator. It samples pushes (a contact point
// on the T's outline, a direction near the inward normal, a length and a speed), simulates each
// from the current state, travels around the T to the start of the best one and pushes open loop,
// replanning when the block strays from the simulated prediction.

#include <algorithm>
#include <array>
#include <cmath>
#include <deque>
#include <limits>
#include <vector>

#include "core/error.h"
#include "embodiments/pusht/pusht.h"
#include "policies/scripted/expert.h"
#include "sim/mujoco_errors.h"
#include "sim/mujoco_ptr.h"
#include "sim/scene_task.h"

namespace rsim::embodiments::pusht::push_t {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kPusherRadius = 15;
constexpr double kStandoff = kPusherRadius + 2;   // pusher centre to contact point at the start
constexpr double kTravelStep = 20;                // units per control step while travelling
constexpr double kArcRadius = 110;                // detour radius about the T's centre of mass
constexpr double kClearance = kPusherRadius + 6;  // travel keeps this far from the T
constexpr double kTravelCharge = 0.02;            // cost per unit of travel, in RMS units
constexpr int kChooseSamples = 128;
constexpr int kPushSamples = 40;
constexpr double kMaxDirection = 0.6;  // rad off the inward normal
constexpr double kStrayUnits = 0.5;    // replan when the block leaves the prediction by this
constexpr double kStrayRadians = 0.01;

Point2 Add(Point2 a, Point2 b) { return {a.x + b.x, a.y + b.y}; }
Point2 Sub(Point2 a, Point2 b) { return {a.x - b.x, a.y - b.y}; }
Point2 Scale(Point2 a, double s) { return {a.x * s, a.y * s}; }
double Norm(Point2 a) { return std::hypot(a.x, a.y); }
Point2 Rotate(Point2 a, double angle) {
  const double c = std::cos(angle), s = std::sin(angle);
  return {c * a.x - s * a.y, s * a.x + c * a.y};
}

// The T's outline in its own frame: counter-clockwise (y up) corners of the 8-sided polygon.
const std::array<Point2, 8>& Outline() {
  static const std::array<Point2, 8> kOutline = {Point2{-60, 0},  Point2{60, 0},   Point2{60, 30},
                                                 Point2{15, 30},  Point2{15, 120}, Point2{-15, 120},
                                                 Point2{-15, 30}, Point2{-60, 30}};
  return kOutline;
}

double Perimeter() {
  double total = 0;
  const auto& o = Outline();
  for (std::size_t i = 0; i < o.size(); ++i) total += Norm(Sub(o[(i + 1) % o.size()], o[i]));
  return total;
}

// RMS distance between the 8 rectangle corners of the T at `block` and at `goal`.
double PoseCost(const Pose2& block, const Pose2& goal) {
  const auto a = TeeRectangles(block);
  const auto b = TeeRectangles(goal);
  double sum = 0;
  for (int r = 0; r < 2; ++r) {
    for (int i = 0; i < 4; ++i) {
      const double dx = a[r][i].x - b[r][i].x, dy = a[r][i].y - b[r][i].y;
      sum += dx * dx + dy * dy;
    }
  }
  return std::sqrt(sum / 8);
}

struct Push {
  Point2 contact;     // on the outline, T frame
  Point2 inward;      // unit inward normal there, T frame
  double angle = 0;   // direction off the inward normal
  double length = 0;  // of the target's travel, units
  double speed = 0;   // target units per step
};

class PushTExpert : public policies::scripted::ScriptedExpert {
 public:
  explicit PushTExpert(const policies::PolicyContext& context)
      : ScriptedExpert(context, "scripted_push_t"),
        layout_(context.model, context.task.scene_xml.string()),
        substeps_(context.task.Substeps(context.model)),
        scratch_(mj_makeData(&context.model)),
        random_(0) {
    if (actions().dim() != 2 || actions().dofs()[0].joint != "pusher_x" ||
        actions().dofs()[1].joint != "pusher_y") {
      throw Error(name() + ": needs the PushT action map (pusher_x, pusher_y); got " +
                  std::to_string(actions().dim()) + " DoFs");
    }
  }

  void Reset(std::uint64_t seed) override {
    random_ = sim::SeededUniform(seed ^ 0x5075736854ull);
    plan_.clear();
    predicted_.clear();
    pushing_ = false;
  }

  void Act(const policies::Observation& observation, policies::ActionChunk& chunk) override {
    const mjData& data = Privileged(observation);
    if (!predicted_.empty() && Strayed(data)) {
      plan_.clear();
      predicted_.clear();
      pushing_ = false;
    }
    if (plan_.empty()) Plan(data);
    chunk.Resize(1, 2);
    chunk.values[0] = plan_.front().x;
    chunk.values[1] = plan_.front().y;
    plan_.pop_front();
    if (!predicted_.empty()) {
      expect_ = predicted_.front();
      predicted_.pop_front();
      check_ = true;
    } else {
      check_ = false;
    }
  }

 private:
  // The block left the pose the open-loop push predicted for this step.
  bool Strayed(const mjData& data) const {
    if (!check_) return false;
    const Pose2 now = layout_.Block(data);
    return std::hypot(now.x - expect_.x, now.y - expect_.y) > kStrayUnits ||
           std::abs(now.theta - expect_.theta) > kStrayRadians;
  }

  void Plan(const mjData& data) {
    const Pose2 block = layout_.Block(data);
    const Point2 pusher = layout_.Pusher(data);
    if (pushing_) {
      pushing_ = false;
      if (PlanPush(data)) return;
    }
    // Choose a push, then travel to its start.
    Push push;
    std::vector<Point2> path;
    if (!Choose(data, block, pusher, push, path)) {
      plan_.push_back(pusher);  // nothing helps: hold still this step and sample again
      return;
    }
    chosen_ = push;
    pushing_ = true;
    for (const Point2& p : path) plan_.push_back(p);
    plan_.push_back(path.back());  // settle at the start point
  }

  // The start point of `push` (pusher centre) and its unit direction, in PushT coordinates.
  static void Geometry(const Pose2& block, const Push& push, Point2& start, Point2& direction) {
    const Point2 local = Sub(push.contact, Scale(push.inward, kStandoff));
    start = Transform(block, local);
    direction = Rotate(Rotate(push.inward, push.angle), block.theta);
  }

  // The targets of a push from `start`: along `direction` at `speed` per step for `length`,
  // then two steps holding the end.
  static std::vector<Point2> Targets(Point2 start, Point2 direction, double length, double speed) {
    std::vector<Point2> out;
    const int n = std::max(1, static_cast<int>(std::ceil(length / speed)));
    for (int k = 1; k <= n; ++k) {
      out.push_back(Add(start, Scale(direction, std::min(length, k * speed))));
    }
    out.push_back(out.back());
    out.push_back(out.back());
    return out;
  }

  // Simulates `targets` from `data` (optionally with the pusher put at rest at `teleport`) and
  // returns the best pose cost reached, the step it was reached at (-1: none better than the
  // start) and whether a step reached success. `poses` receives the block pose after each step.
  struct Outcome {
    double cost = 0;
    int best_step = -1;
    bool success = false;
    std::vector<Pose2> poses;
  };
  Outcome Simulate(const mjData& data, const std::vector<Point2>& targets, const Point2* teleport) {
    mj_copyData(scratch_.get(), &model(), &data);
    if (teleport != nullptr) {
      layout_.SetPusher(*scratch_, *teleport);
      for (int i = 0; i < model().nv; ++i) scratch_->qvel[i] = 0;
    }
    Outcome out;
    out.cost = PoseCost(layout_.Block(*scratch_), layout_.goal());
    for (std::size_t k = 0; k < targets.size(); ++k) {
      const double action[2] = {targets[k].x, targets[k].y};
      actions().Apply(action, *scratch_);
      sim::RunMujoco("planning mj_step", [&] {
        for (int s = 0; s < substeps_; ++s) mj_step(&model(), scratch_.get());
      });
      const Pose2 pose = layout_.Block(*scratch_);
      out.poses.push_back(pose);
      if (Coverage(pose, layout_.goal()) >= kSuccessCoverage) {
        out.best_step = static_cast<int>(k);
        out.success = true;
        out.cost = PoseCost(pose, layout_.goal());
        return out;
      }
      const double cost = PoseCost(pose, layout_.goal());
      if (cost < out.cost) {
        out.cost = cost;
        out.best_step = static_cast<int>(k);
      }
    }
    return out;
  }

  Push SamplePush() {
    const auto& o = Outline();
    double at = random_.In(0, Perimeter());
    Push push;
    for (std::size_t i = 0; i < o.size(); ++i) {
      const Point2 a = o[i], b = o[(i + 1) % o.size()];
      const double len = Norm(Sub(b, a));
      if (at <= len || i + 1 == o.size()) {
        const Point2 along = Scale(Sub(b, a), 1.0 / len);
        // Keep 3 units off the corners, where the normal is ambiguous.
        const double t = std::clamp(at, std::min(3.0, len / 2), std::max(len - 3.0, len / 2));
        push.contact = Add(a, Scale(along, t));
        push.inward = {-along.y, along.x};  // left of a counter-clockwise edge
        break;
      }
      at -= len;
    }
    push.angle = random_.In(-kMaxDirection, kMaxDirection);
    push.length = random_.In(5, 90);
    push.speed = random_.In(5, 20);
    return push;
  }

  bool Inside(Point2 p) const { return p.x >= 0 && p.x <= 512 && p.y >= 0 && p.y <= 512; }

  bool Choose(const mjData& data, const Pose2& block, Point2 pusher, Push& best_push,
              std::vector<Point2>& best_path) {
    const double now = PoseCost(block, layout_.goal());
    struct Candidate {
      Push push;
      double cost;
    };
    std::vector<Candidate> candidates;
    for (int i = 0; i < kChooseSamples; ++i) {
      const Push push = SamplePush();
      Point2 start, direction;
      Geometry(block, push, start, direction);
      if (!Inside(start) || DistanceToTee(block, start) < kStandoff - 0.5) continue;
      const Outcome outcome =
          Simulate(data, Targets(start, direction, push.length, push.speed), &start);
      if (outcome.best_step < 0) continue;
      // A push that succeeds wins outright; otherwise rank by the pose it reaches.
      candidates.push_back({push, outcome.success ? -1e6 : outcome.cost});
    }
    std::sort(candidates.begin(), candidates.end(),
              [](const Candidate& a, const Candidate& b) { return a.cost < b.cost; });
    double best = std::numeric_limits<double>::infinity();
    bool found = false;
    for (std::size_t i = 0; i < candidates.size() && i < 12; ++i) {
      if (candidates[i].cost > now - 0.2) break;
      Point2 start, direction;
      Geometry(block, candidates[i].push, start, direction);
      std::vector<Point2> path;
      double length = 0;
      const Point2 outward = Rotate(Scale(candidates[i].push.inward, -1), block.theta);
      if (!Path(block, pusher, start, outward, path, length)) continue;
      const double score = candidates[i].cost + kTravelCharge * length;
      if (score < best) {
        best = score;
        best_push = candidates[i].push;
        best_path = std::move(path);
        found = true;
      }
    }
    return found;
  }

  // Variations of the chosen push from the exact current state; executes the best.
  bool PlanPush(const mjData& data) {
    const Pose2 block = layout_.Block(data);
    const double now = PoseCost(block, layout_.goal());
    Outcome best;
    best.cost = now - 0.05;
    std::vector<Point2> best_targets;
    for (int i = 0; i < kPushSamples; ++i) {
      Push push = chosen_;
      if (i > 0) {
        push.angle = std::clamp(push.angle + random_.In(-0.2, 0.2), -0.9, 0.9);
        push.length *= random_.In(0.4, 1.4);
        push.speed = std::clamp(push.speed * random_.In(0.6, 1.5), 2.0, 25.0);
        const Point2 along{push.inward.y, -push.inward.x};
        push.contact = Add(push.contact, Scale(along, random_.In(-4, 4)));
      }
      Point2 start, direction;
      Geometry(block, push, start, direction);
      if (!Inside(start)) continue;
      std::vector<Point2> targets = {start};
      for (const Point2& t : Targets(start, direction, push.length, push.speed)) {
        targets.push_back(t);
      }
      Outcome outcome = Simulate(data, targets, nullptr);
      if (outcome.best_step < 0) continue;
      const bool better =
          (outcome.success && !best.success) ||
          (outcome.success == best.success &&
           (outcome.success ? outcome.best_step < best.best_step : outcome.cost < best.cost));
      if (better) {
        best = std::move(outcome);
        best_targets = std::move(targets);
      }
    }
    if (best_targets.empty()) return false;
    for (int k = 0; k <= best.best_step; ++k) {
      plan_.push_back(best_targets[k]);
      predicted_.push_back(best.poses[k]);
    }
    return true;
  }

  // True when the segment a-b keeps `clearance` from the T.
  static bool Clear(const Pose2& block, Point2 a, Point2 b, double clearance) {
    const double len = Norm(Sub(b, a));
    const int n = std::max(1, static_cast<int>(std::ceil(len / 3)));
    for (int i = 0; i <= n; ++i) {
      if (DistanceToTee(block, Add(a, Scale(Sub(b, a), double(i) / n))) < clearance) {
        return false;
      }
    }
    return true;
  }

  // A travel path from `from` to `to` that keeps clear of the T: off the block along the
  // distance's gradient, then straight if that is clear, else the shortest way over a graph of
  // points on a circle about the T's centre of mass, coming in along `outward` (the push's
  // outward direction) for the last 30 units. Targets are spaced kTravelStep apart and end at
  // `to`. False when no way is clear.
  bool Path(const Pose2& block, Point2 from, Point2 to, Point2 outward,
            std::vector<Point2>& targets, double& length) const {
    std::vector<Point2> best = {from};
    for (int i = 0; i < 12; ++i) {
      const Point2 p = best.back();
      const double d = DistanceToTee(block, p);
      if (d >= kClearance + 4) break;
      const double h = 0.5;
      const Point2 g{DistanceToTee(block, {p.x + h, p.y}) - DistanceToTee(block, {p.x - h, p.y}),
                     DistanceToTee(block, {p.x, p.y + h}) - DistanceToTee(block, {p.x, p.y - h})};
      const double n = Norm(g);
      if (n < 1e-9) break;
      best.push_back(Add(p, Scale(g, 5 / n)));
    }
    const Point2 last = best.back();
    const double final_clearance = kStandoff - 1;
    const double travel_clearance = kClearance - 4;
    if (Clear(block, last, to, final_clearance) &&
        (Norm(Sub(to, last)) < 40 || Clear(block, last, to, travel_clearance))) {
      best.push_back(to);
    } else {
      const Point2 approach = Add(to, Scale(outward, 30));
      if (!Clear(block, approach, to, final_clearance)) return false;
      // Nodes: 0 the start, 1 the approach point, then the circle.
      std::vector<Point2> nodes = {last, approach};
      const Point2 centre = Transform(block, kTeeCentreOfMass);
      constexpr int kRing = 20;
      for (int i = 0; i < kRing; ++i) {
        const double ang = 2 * kPi * i / kRing;
        nodes.push_back({std::clamp(centre.x + kArcRadius * std::cos(ang), 0.0, 512.0),
                         std::clamp(centre.y + kArcRadius * std::sin(ang), 0.0, 512.0)});
      }
      const std::size_t n = nodes.size();
      std::vector<double> dist(n, std::numeric_limits<double>::infinity());
      std::vector<int> previous(n, -1);
      std::vector<bool> done(n, false);
      dist[0] = 0;
      for (std::size_t round = 0; round < n; ++round) {
        int u = -1;
        for (std::size_t i = 0; i < n; ++i) {
          if (!done[i] && (u < 0 || dist[i] < dist[u])) u = static_cast<int>(i);
        }
        if (u < 0 || !std::isfinite(dist[u]) || u == 1) break;
        done[u] = true;
        for (std::size_t v = 0; v < n; ++v) {
          if (done[v]) continue;
          const double w = Norm(Sub(nodes[v], nodes[u]));
          if (dist[u] + w >= dist[v]) continue;
          // Ring neighbours far apart cut through the T; the clearance test decides.
          if (!Clear(block, nodes[u], nodes[v], travel_clearance)) continue;
          dist[v] = dist[u] + w;
          previous[v] = u;
        }
      }
      if (!std::isfinite(dist[1])) return false;
      std::vector<Point2> chain;
      for (int v = 1; v > 0; v = previous[v]) chain.push_back(nodes[v]);
      best.insert(best.end(), chain.rbegin(), chain.rend());
      best.push_back(to);
    }
    // Walk the polyline, one target every kTravelStep of its length, ending at `to`.
    targets.clear();
    length = 0;
    for (std::size_t i = 1; i < best.size(); ++i) length += Norm(Sub(best[i], best[i - 1]));
    const int steps = std::max(1, static_cast<int>(std::ceil(length / kTravelStep)));
    std::size_t segment = 1;
    double walked = 0;  // length of the segments before `segment`
    for (int k = 1; k <= steps; ++k) {
      const double at = length * k / steps;
      while (segment + 1 < best.size() &&
             walked + Norm(Sub(best[segment], best[segment - 1])) < at) {
        walked += Norm(Sub(best[segment], best[segment - 1]));
        ++segment;
      }
      const Point2 seg = Sub(best[segment], best[segment - 1]);
      const double len = Norm(seg);
      const double t = len > 0 ? std::clamp((at - walked) / len, 0.0, 1.0) : 1.0;
      targets.push_back(Add(best[segment - 1], Scale(seg, t)));
    }
    targets.back() = to;
    return true;
  }

  PushtLayout layout_;
  int substeps_;
  sim::DataPtr scratch_;
  sim::SeededUniform random_;
  std::deque<Point2> plan_;
  std::deque<Pose2> predicted_;
  Pose2 expect_;
  bool check_ = false;
  bool pushing_ = false;
  Push chosen_;
};

}  // namespace

std::unique_ptr<policies::Policy> CreateExpert(const policies::PolicyContext& context) {
  return std::make_unique<PushTExpert>(context);
}

}  // namespace rsim::embodiments::pusht::push_t
