// The Panda's pick_place expert: timed waypoints of the grasp point (above the cube, down around it
// at the cube's yaw folded into a quarter turn, close, lift, carry over the basket, lower, let go,
// back up), IK over the 7 arm joints, the gripper in normalised units.

#include <cmath>
#include <numbers>

#include "policies/scripted/expert.h"

namespace rsim::embodiments::franka_panda::pick_place {
namespace {

namespace scripted = policies::scripted;
using scripted::Quat;
using scripted::Vec3;

// Grasp-point heights: the cube's centre is grasped 5 mm above its middle (deeper in the pads);
// it is carried with its bottom 11 cm above the basket's rim and let go 4 cm above the basket's
// floor.
constexpr double kGraspLift = 0.005;
constexpr double kApproach = 0.10;  // above the cube before descending
constexpr double kCarryZ = 0.22;
constexpr double kReleaseZ = 0.105;

// Gripper pointing straight down (site z = world -z) with its fingers closing along
// (cos yaw, sin yaw, 0) (site y); yaw 0 is the home pose's orientation.
Quat DownAt(double yaw) {
  const double c = std::cos(yaw), s = std::sin(yaw);
  return scripted::QuatFromAxes({-s, c, 0}, {c, s, 0});  // site z = x * y = world -z
}

// The cube's yaw folded into [-pi/4, pi/4] (a cube looks the same every quarter turn).
double GraspYaw(const mjData& data, int body) {
  const double* m = data.xmat + 9 * body;
  double yaw = std::atan2(m[3], m[0]);
  const double quarter = std::numbers::pi / 2;
  yaw -= quarter * std::round(yaw / quarter);
  return yaw;
}

class PickPlaceExpert : public scripted::WaypointExpert {
 public:
  explicit PickPlaceExpert(const policies::PolicyContext& context)
      : WaypointExpert(context, "scripted_pick_place", "grip_site", {.count = 7, .gripper = true},
                       "the Panda's 7 arm DoFs and its gripper DoF; run it with both of "
                       "franka_panda's action groups bound"),
        cube_(Require(mjOBJ_BODY, "cube")),
        basket_(Require(mjOBJ_BODY, "basket")) {}

 private:
  void Plan(const mjData& data, scripted::Trajectory& plan) override {
    const Vec3 cube = scripted::BodyPos(data, cube_);
    const Vec3 basket = scripted::BodyPos(data, basket_);
    const Quat grasp = DownAt(GraspYaw(data, cube_));
    const Quat place = DownAt(0.0);
    plan.pose(0).gripper = scripted::kOpen;
    double t = 0;
    auto to = [&](double dt, const Vec3& pos, const Quat& quat, double gripper) {
      t += dt;
      plan.To(t, pos, quat, gripper);
    };
    const Vec3 at_cube = {cube[0], cube[1], cube[2] + kGraspLift};
    const Vec3 above_cube = {cube[0], cube[1], cube[2] + kApproach};
    const Vec3 lifted = {cube[0], cube[1], kCarryZ};
    const Vec3 over_basket = {basket[0], basket[1], basket[2] + kCarryZ};
    const Vec3 release = {basket[0], basket[1], basket[2] + kReleaseZ};
    to(1.5, above_cube, grasp, scripted::kOpen);     // above the cube
    to(1.0, at_cube, grasp, scripted::kOpen);        // down around it
    to(0.5, at_cube, grasp, scripted::kClosed);      // close
    to(0.3, at_cube, grasp, scripted::kClosed);      // squeeze
    to(1.0, lifted, grasp, scripted::kClosed);       // lift
    to(1.5, over_basket, place, scripted::kClosed);  // carry
    to(0.8, release, place, scripted::kClosed);      // lower into the basket
    to(0.5, release, place, scripted::kOpen);        // let go
    to(1.0, over_basket, place, scripted::kOpen);    // back up
  }

  int cube_, basket_;
};

}  // namespace

std::unique_ptr<policies::Policy> CreateExpert(const policies::PolicyContext& context) {
  return std::make_unique<PickPlaceExpert>(context);
}

}  // namespace rsim::embodiments::franka_panda::pick_place
