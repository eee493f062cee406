// ALOHA transfer-cube's expert: the right arm grasps the cube tilted below the horizontal, lifts it
// and carries it to the hand-over point; the left arm closes in on the cube (its grasp target
// follows the cube every step), closes, and the right arm lets go and backs off.

#include <cmath>
#include <numbers>

#include "embodiments/aloha/transfer_cube_expert.h"

namespace rsim::embodiments::aloha {
namespace {

class TransferCubeExpert : public BimanualExpert {
 public:
  TransferCubeExpert(const policies::PolicyContext& context, const TransferCubeLayout& layout)
      : BimanualExpert(context, layout.expert_name, layout.sites),
        cube_(Require(mjOBJ_BODY, layout.cube_body)),
        cube_rest_z_(layout.cube_rest_z) {}

 private:
  static constexpr Vec3 kMeet = {0.0, 0.5, 0.25};  // hand-over point
  // Right gripper pitch below the horizontal. ACT tilts it 60 deg; on this arm 60 deg puts the
  // wrist pitch joint near 0 at the grasp (forearm and wrist rolls aligned), where the IK
  // winds the two rolls up to +-1.4 rad in opposite directions. At 75 deg they stay under 0.2.
  static constexpr double kRightTilt = 75.0 * std::numbers::pi / 180.0;
  static constexpr Vec3 kLeftGraspOffset = {-0.005, 0, 0};  // left site vs the cube centre

  void Plan(const mjData& data) override {
    Vec3 cube = policies::scripted::BodyPos(data, cube_);
    if (cube_rest_z_) cube[2] = *cube_rest_z_;
    const double c = std::cos(kRightTilt), s = std::sin(kRightTilt);
    // Right: pointing kRightTilt below the horizontal towards -x, fingers closing along y.
    const Quat right_grasp = policies::scripted::QuatFromAxes({-c, 0, -s}, {0, -1, 0});
    // Left: pointing +x at the hand-over, fingers closing along z (vertical).
    const Quat left_grasp = policies::scripted::QuatFromAxes({1, 0, 0}, {0, 0, 1});
    policies::scripted::Trajectory& right = arm(kRight).trajectory;
    policies::scripted::Trajectory& left = arm(kLeft).trajectory;

    double t = 1.0;  // above the cube; the left arm waits beside the hand-over point
    right.To(t, cube + Vec3{0, 0, 0.08}, right_grasp, kOpen);
    left.To(t + 0.5, kMeet + Vec3{-0.12, 0, 0}, left_grasp, kOpen);
    t += 0.7;  // down to the cube
    right.To(t, cube);
    t += 0.5;  // close
    right.To(t, {}, {}, kClosed);
    t += 0.2;
    right.To(t);
    t += 0.8;  // lift
    right.To(t, cube + Vec3{0, 0, 0.10});
    t += 1.2;  // carry to the hand-over point
    right.To(t, kMeet + Vec3{0.02, 0, 0});
    left.To(t);
    approach_start_ = t;
    t += 0.8;  // left closes in on the cube (target re-read every step)
    left_grasp_.clear();
    left_grasp_.push_back(left.To(t, kMeet + kLeftGraspOffset));
    right.To(t);
    close_start_ = t;
    t += 0.5;  // left closes
    left_grasp_.push_back(left.To(t, {}, {}, kClosed));
    right.To(t);
    t += 0.2;
    left_grasp_.push_back(left.To(t));
    right.To(t);
    t += 0.4;  // right lets go and backs off
    right.To(t, {}, {}, kOpen);
    t += 0.6;
    right.To(t, kMeet + Vec3{0.12, 0, 0.03});
  }

  void Correct(double time, const mjData& data) override {
    if (time < approach_start_ || time >= close_start_) return;
    const Vec3 goal = policies::scripted::BodyPos(data, cube_) + kLeftGraspOffset;
    for (std::size_t i : left_grasp_) arm(kLeft).trajectory.pose(i).pos = goal;
  }

  int cube_;
  std::optional<double> cube_rest_z_;
  double approach_start_ = 0, close_start_ = 0;
  std::vector<std::size_t> left_grasp_;
};

}  // namespace

std::unique_ptr<policies::Policy> MakeTransferCubeExpert(const policies::PolicyContext& context,
                                                         const TransferCubeLayout& layout) {
  return std::make_unique<TransferCubeExpert>(context, layout);
}

namespace transfer_cube {
std::unique_ptr<policies::Policy> CreateExpert(const policies::PolicyContext& context) {
  return MakeTransferCubeExpert(
      context,
      {.expert_name = "scripted_transfer_cube", .sites = kRsimGripperSites, .cube_body = "cube"});
}
}  // namespace transfer_cube

}  // namespace rsim::embodiments::aloha
