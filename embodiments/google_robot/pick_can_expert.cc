// The Google Robot's pick_can expert: phases reach above the can, descend to the grasp height,
// close, lift, with the commanded TCP moving at a bounded speed; IK over the 7 arm joints with an
// integral bias that takes up the joints' friction dead band once the command settles. Through
// the cartesian_delta group (when a skill binds it) the same bias acts on the TCP's position.

#include <algorithm>
#include <cmath>

#include "policies/scripted/expert.h"

namespace rsim::embodiments::google_robot::pick_can {
namespace {

using policies::scripted::kClosed;
using policies::scripted::kOpen;
using policies::scripted::Vec3;

constexpr double kAbove = 0.10;  // reach: TCP this far above the can's top
constexpr double kGraspBelowCentre = 0.01;
constexpr double kLiftBy = 0.15;
constexpr double kMaxSpeed = 0.15;  // m/s of the commanded TCP
constexpr int kCloseSteps = 3;
constexpr int kReachMaxSteps = 20;
constexpr int kDescendMaxSteps = 10;
// Joint frictionloss (1 N m) over the soft servos (kp 10-40) leaves a dead band of up to 0.1 rad.
// Once the commanded TCP stops, the expert integrates the joint error into a bias added to the
// targets (gain per control step, clamped); the bias restarts at every phase change.
constexpr double kBiasGain = 0.6;
constexpr double kBiasLimit = 0.3;
constexpr double kTcpBiasLimit = 0.05;  // m, through the cartesian group

double Distance(const Vec3& a, const Vec3& b) {
  using policies::scripted::operator-;
  return policies::scripted::Norm(a - b);
}

class PickCanExpert : public policies::scripted::ScriptedExpert {
 public:
  explicit PickCanExpert(const policies::PolicyContext& context)
      : ScriptedExpert(context, "scripted_pick_can"),
        arm_(BindArm("tcp", {.count = 7, .gripper = true}, "7 arm DoFs and one gripper DoF")),
        can_(model().jnt_bodyid[Require(mjOBJ_JOINT, "can_joint")]),
        can_half_height_(0.5 * context.task.ObjectNumber("/can/height_m")),
        dt_(1.0 / control_hz()) {
    targets_.assign(arm_.q.size(), 0.0);
  }

  void Reset(std::uint64_t /*seed*/) override { started_ = false; }

  void Act(const policies::Observation& observation, policies::ActionChunk& chunk) override {
    const mjData& data = Privileged(observation);
    const Vec3 tcp = policies::scripted::SitePos(data, arm_.site);
    const Vec3 can = policies::scripted::BodyPos(data, can_);
    if (!started_) {
      arm_.LoadJoints(data);
      command_ = tcp;
      phase_ = Phase::kReach;
      phase_steps_ = 0;
      bias_.assign(arm_.q.size(), 0.0);
      tcp_bias_ = {};
      started_ = true;
    }
    Vec3 desired = command_;
    double gripper = kOpen;
    const Vec3 above = {can[0], can[1], can[2] + can_half_height_ + kAbove};
    const Vec3 grasp = {can[0], can[1], can[2] - kGraspBelowCentre};
    switch (phase_) {
      case Phase::kReach:
        desired = above;
        if ((Distance(tcp, above) < 0.02 && Distance(command_, above) < 1e-6) ||
            phase_steps_ >= kReachMaxSteps) {
          Enter(Phase::kDescend);
        }
        break;
      case Phase::kDescend:
        desired = grasp;
        if ((Distance(tcp, grasp) < 0.012 && Distance(command_, grasp) < 1e-6) ||
            phase_steps_ >= kDescendMaxSteps) {
          Enter(Phase::kClose);
          hold_ = command_;
        }
        break;
      case Phase::kClose:
        desired = hold_;
        gripper = kClosed;
        if (phase_steps_ >= kCloseSteps) Enter(Phase::kLift);
        break;
      case Phase::kLift:
        desired = {hold_[0], hold_[1], hold_[2] + kLiftBy};
        gripper = kClosed;
        break;
    }
    ++phase_steps_;
    const double length = policies::scripted::MoveToward(command_, desired, kMaxSpeed * dt_);
    const bool settled = length < 1e-9;

    // Gripper pointing down with its fingers closing along world y: the arm's natural downward
    // pose (every pitch joint summing to pi, the rolls at zero). Columns x, y, z.
    const double mat[9] = {-1, 0, 0, 0, 1, 0, 0, 0, -1};
    policies::scripted::IkTarget target;
    target.pos = command_;
    mju_mat2Quat(target.quat.data(), mat);
    target.use_orientation = true;
    if (arm_.cartesian != nullptr) {
      // Through the cartesian group the dead band is taken up the same way, in TCP position.
      for (std::size_t k = 0; k < 3; ++k) {
        if (settled) tcp_bias_[k] += kBiasGain * (command_[k] - tcp[k]);
        tcp_bias_[k] = std::clamp(tcp_bias_[k], -kTcpBiasLimit, kTcpBiasLimit);
        target.pos[k] = command_[k] + tcp_bias_[k];
      }
      const std::span<double> row = StartRow(observation, chunk);
      DriveArm(arm_, data, target, row);
      row[*arm_.gripper] = gripper;
      return;
    }
    arm_.Solve(data, target);
    for (std::size_t j = 0; j < arm_.q.size(); ++j) {
      if (settled) bias_[j] += kBiasGain * (arm_.q[j] - data.qpos[arm_.qpos[j]]);
      bias_[j] = std::clamp(bias_[j], -kBiasLimit, kBiasLimit);
      targets_[j] = arm_.q[j] + bias_[j];
    }
    const std::span<double> row = StartRow(observation, chunk);
    WriteArm(arm_, targets_, row);
    row[*arm_.gripper] = gripper;
  }

 private:
  enum class Phase { kReach, kDescend, kClose, kLift };

  void Enter(Phase phase) {
    phase_ = phase;
    phase_steps_ = 0;
    std::fill(bias_.begin(), bias_.end(), 0.0);
    tcp_bias_ = {};
  }

  policies::scripted::ExpertArm arm_;
  int can_;
  double can_half_height_;  // task.yaml objects.can.height_m / 2
  double dt_;
  std::vector<double> bias_, targets_;
  bool started_ = false;
  Phase phase_ = Phase::kReach;
  int phase_steps_ = 0;
  Vec3 command_{}, hold_{}, tcp_bias_{};
};

}  // namespace

std::unique_ptr<policies::Policy> CreateExpert(const policies::PolicyContext& context) {
  return std::make_unique<PickCanExpert>(context);
}

}  // namespace rsim::embodiments::google_robot::pick_can
