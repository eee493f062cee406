// The SO-100's pick_lift expert: the jaw pointing down across the cube face nearest the arm's
// natural closing direction, timed waypoints above the cube, down, close, lift; IK over the five
// arm joints, the jaw in joint radians through the action map.

#include <algorithm>
#include <cmath>
#include <numbers>

#include "policies/scripted/expert.h"

namespace rsim::embodiments::so100_follower::pick_lift {
namespace {

using policies::scripted::Quat;
using policies::scripted::Vec3;

constexpr double kJawOpen = 1.0;       // rad: about 6 cm between the pads
constexpr double kJawClosed = -0.17;   // rad: near the lower limit (squeezes what is between)
constexpr double kAbove = 0.06;        // m above the grasp point for the approach
constexpr double kGraspAbove = 0.003;  // site above the cube centre at the grasp
constexpr double kLift = 0.08;         // m

class PickLiftExpert : public policies::scripted::WaypointExpert {
 public:
  explicit PickLiftExpert(const policies::PolicyContext& context)
      : WaypointExpert(
            context, "scripted_pick_lift", "gripper_site",
            {.names = {"shoulder_pan", "shoulder_lift", "elbow_flex", "wrist_flex", "wrist_roll"},
             .gripper = true,
             .gripper_joint = "gripper"},
            "the so100_follower 6-D joint-position action"),
        cube_(Require(mjOBJ_BODY, "cube")) {}

 private:
  // The jaw is a joint: its planned opening is in radians, mapped like any joint.
  double GripperAction(double jaw) const override {
    return actions().ToAction(*arm().gripper, jaw);
  }

  void Plan(const mjData& data, policies::scripted::Trajectory& plan) override {
    const Vec3 cube = policies::scripted::BodyPos(data, cube_);
    // The cube's yaw, from its x axis.
    const double* m = data.xmat + 9 * cube_;
    const double yaw = std::atan2(m[3], m[0]);
    // The jaw's natural closing direction at this pan angle is the direction from the pan axis
    // to the cube turned by +90 deg; pick the cube face normal nearest to it.
    const int pan = model().dof_jntid[arm().dofs[0]];
    const double rx = cube[0] - data.xanchor[3 * pan];
    const double ry = cube[1] - data.xanchor[3 * pan + 1];
    const double natural = std::atan2(rx, -ry);
    double best = yaw;
    for (int k = -4; k <= 4; ++k) {
      const double a = yaw + k * std::numbers::pi / 2;
      if (std::abs(std::remainder(a - natural, 2 * std::numbers::pi)) <
          std::abs(std::remainder(best - natural, 2 * std::numbers::pi))) {
        best = a;
      }
    }
    // Jaw pointing down: the site's y axis (back up the jaw) is world +z.
    const Quat grasp =
        policies::scripted::QuatFromAxes({std::cos(best), std::sin(best), 0}, {0, 0, 1});

    plan.pose(0).gripper = data.qpos[actions().dofs()[*arm().gripper].qpos_address];
    const Vec3 at = {cube[0], cube[1], cube[2] + kGraspAbove};
    plan.Pick({.above = 1.0, .at = 1.8, .closed = 2.3, .held = 2.5, .lifted = 3.5}, at, kAbove,
              kLift, grasp, kJawOpen, kJawClosed);
  }

  int cube_;
};

}  // namespace

std::unique_ptr<policies::Policy> CreateExpert(const policies::PolicyContext& context) {
  return std::make_unique<PickLiftExpert>(context);
}

}  // namespace rsim::embodiments::so100_follower::pick_lift
