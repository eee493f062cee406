// The WidowX's put_on_towel expert: pointing down with the closing axis across the spoon (the
// side nearer the arm's natural closing direction), timed waypoints up, down, close, lift, carry
// with the hand's angle to the arm kept while the waist turns, lower onto the towel, open, back up;
// IK over the six arm joints, the gripper normalised.

#include <algorithm>
#include <cmath>
#include <numbers>

#include "policies/scripted/expert.h"

namespace rsim::embodiments::widowx::put_on_towel {
namespace {

using policies::scripted::kClosed;
using policies::scripted::kOpen;
using policies::scripted::Quat;
using policies::scripted::Vec3;

constexpr double kGraspAbove = 0.002;  // site above the spoon centre at the grasp
constexpr double kClearance = 0.004;   // spoon bottom above the towel top at the release
constexpr double kHover = 0.08;        // m above the grasp for the approach and the lift
constexpr double kPlaceHover = 0.06;   // m above the release point for the approach

// Pointing straight down (site x, the pointing axis, along world -z) with the closing axis
// (site y) at `angle` about world z.
Quat Down(double angle) {
  return policies::scripted::QuatFromAxes({0, 0, -1}, {std::cos(angle), std::sin(angle), 0});
}

class PutOnTowelExpert : public policies::scripted::WaypointExpert {
 public:
  explicit PutOnTowelExpert(const policies::PolicyContext& context)
      : WaypointExpert(
            context, "scripted_put_on_towel", "gripper_site",
            {.names = {"waist", "shoulder", "elbow", "forearm_roll", "wrist_angle", "wrist_rotate"},
             .gripper = true,
             .gripper_joint = "gripper"},
            "the widowx arm (group 1) and gripper (group 2) actions"),
        spoon_(Require(mjOBJ_GEOM, "spoon")),
        towel_(Require(mjOBJ_GEOM, "towel")) {}

 private:
  // The closing-axis angle (about world z) across an object whose long axis is at `yaw`, of the
  // two the one nearer the arm's natural closing direction at (x, y) (the direction from the
  // waist axis turned by +90 deg).
  double ClosingAngle(double x, double y, double yaw, const mjData& data) const {
    const int waist = model().dof_jntid[arm().dofs[0]];
    const double natural =
        std::atan2(y - data.xanchor[3 * waist + 1], x - data.xanchor[3 * waist]) +
        std::numbers::pi / 2;
    const double across = yaw + std::numbers::pi / 2;
    const double flipped = across + std::numbers::pi;
    return std::abs(std::remainder(across - natural, 2 * std::numbers::pi)) <=
                   std::abs(std::remainder(flipped - natural, 2 * std::numbers::pi))
               ? across
               : flipped;
  }

  void Plan(const mjData& data, policies::scripted::Trajectory& plan) override {
    const int spoon_body = model().geom_bodyid[spoon_];
    const int towel_body = model().geom_bodyid[towel_];
    const double* s = data.xpos + 3 * spoon_body;
    const double* t = data.xpos + 3 * towel_body;
    const double* m = data.xmat + 9 * spoon_body;
    const double spoon_yaw = std::atan2(m[3], m[0]);  // of its long (body x) axis
    const int waist = model().dof_jntid[arm().dofs[0]];
    const double* w = data.xanchor + 3 * waist;
    const double spoon_bearing = std::atan2(s[1] - w[1], s[0] - w[0]);
    const double towel_bearing = std::atan2(t[1] - w[1], t[0] - w[0]);

    const double grasp_angle = ClosingAngle(s[0], s[1], spoon_yaw, data);
    // The hand keeps its angle to the arm while the waist turns to the towel.
    const double place_angle = grasp_angle + (towel_bearing - spoon_bearing);
    const Quat grasp = Down(grasp_angle);
    const Quat place = Down(place_angle);

    plan.pose(0).gripper = NormalisedOpening(data, *arm().gripper);

    const Vec3 at = {s[0], s[1], s[2] + kGraspAbove};
    // Release: the spoon's centre over the towel's, its bottom kClearance above the towel top.
    const double towel_top = t[2] + model().geom_size[3 * towel_ + 2];
    const double spoon_half = model().geom_size[3 * spoon_ + 2];
    const Vec3 drop = {t[0], t[1], towel_top + spoon_half + kClearance + kGraspAbove};
    const Vec3 over = {drop[0], drop[1], drop[2] + kPlaceHover};
    const Vec3 away = {drop[0], drop[1], drop[2] + kHover};
    plan.Pick({.above = 1.6, .at = 2.6, .closed = 3.4, .held = 3.6, .lifted = 4.6}, at, kHover,
              kHover, grasp, kOpen, kClosed);
    plan.To(6.4, over, place, kClosed);
    plan.To(7.4, drop, place, kClosed);
    plan.To(8.0, drop, place, kOpen);
    plan.To(9.0, away, place, kOpen);
  }

  int spoon_, towel_;
};

}  // namespace

std::unique_ptr<policies::Policy> CreateExpert(const policies::PolicyContext& context) {
  return std::make_unique<PutOnTowelExpert>(context);
}

}  // namespace rsim::embodiments::widowx::put_on_towel
