// The UR arms' push_to_target expert: approach behind the block on the block-goal line at hover
// height, descend, push closed-loop along the line (re-approaching when the block slips off it),
// with the paddle face along the push line, joint targets from IK plus gravity feed-forward, and
// the commanded point moving at a bounded speed. It acts through the 6-D joint-position action,
// or through the cartesian_delta group (whose controller feeds gravity forward) when a skill binds
// it.

#include <algorithm>
#include <cmath>

#include "core/error.h"
#include "policies/scripted/expert.h"

namespace rsim::embodiments::ur5e::push_to_target {
namespace {

using policies::scripted::Vec3;

constexpr double kPaddleHalf = 0.006;   // the paddle's half thickness along the push axis
constexpr double kStandOff = 0.05;      // approach point behind the block's back face
constexpr double kHoverHeight = 0.10;   // pusher centre height while travelling
constexpr double kPushHeight = 0.027;   // pusher centre height while pushing
constexpr double kPushDepth = 0.02;     // how far inside the block the push target sits
constexpr double kMaxSpeed = 0.4;       // m/s of the commanded target
constexpr double kLateralSlip = 0.025;  // m off the push line before re-approaching
constexpr double kDone = 0.008;         // m from the goal: stop pushing

class PushExpert : public policies::scripted::ScriptedExpert {
 public:
  explicit PushExpert(const policies::PolicyContext& context)
      : ScriptedExpert(context, "scripted_push_to_target"),
        arm_(BindArm("pusher", {.count = 6}, "one 6-DoF arm action group")),
        block_(model().jnt_bodyid[Require(mjOBJ_JOINT, "block_joint")]),
        goal_mocap_(RequireMocap("goal")),
        block_half_(0.5 * context.task.ObjectNumber("/block/size_m/0")),
        dt_(1.0 / control_hz()) {
    if (actions().dim() != 6) {
      throw Error(name() + ": expected one 6-DoF arm action group; got " +
                  std::to_string(actions().dim()) + " action DoFs");
    }
    for (std::size_t j = 0; j < arm_.action_index.size(); ++j) {
      const int actuator = actions().dofs()[arm_.action_index[j]].actuator_id;
      const double kp = model().actuator_gainprm[actuator * mjNGAIN];
      kp_.push_back(kp > 0 ? kp : 1.0);
    }
    ctrl_.assign(arm_.dofs.size(), 0.0);
  }

  void Reset(std::uint64_t /*seed*/) override { started_ = false; }

  void Act(const policies::Observation& observation, policies::ActionChunk& chunk) override {
    const mjData& data = Privileged(observation);
    const Vec3 tip = policies::scripted::SitePos(data, arm_.site);
    if (!started_) {
      arm_.LoadJoints(data);
      command_ = tip;
      phase_ = Phase::kApproach;
      started_ = true;
    }
    const Vec3 block = policies::scripted::BodyPos(data, block_);
    const double* g = data.mocap_pos + 3 * goal_mocap_;
    double ux = g[0] - block[0], uy = g[1] - block[1];
    const double distance = std::hypot(ux, uy);
    if (distance > 1e-9) {
      ux /= distance;
      uy /= distance;
    } else {
      ux = 1;
      uy = 0;
    }
    // Pusher position relative to the block, along the push line and across it.
    const double rx = tip[0] - block[0], ry = tip[1] - block[1];
    const double along = rx * ux + ry * uy;
    const double across = -rx * uy + ry * ux;
    const double contact = block_half_ + kPaddleHalf;  // paddle centre when the faces touch

    Vec3 desired = command_;
    const double sx = block[0] - (contact + kStandOff) * ux;
    const double sy = block[1] - (contact + kStandOff) * uy;
    switch (phase_) {
      case Phase::kApproach:
        desired = {sx, sy, kHoverHeight};
        if (std::hypot(tip[0] - sx, tip[1] - sy) < 0.015 &&
            std::abs(tip[2] - kHoverHeight) < 0.02) {
          phase_ = Phase::kDescend;
        }
        break;
      case Phase::kDescend:
        desired = {sx, sy, kPushHeight};
        if (std::abs(tip[2] - kPushHeight) < 0.008) phase_ = Phase::kPush;
        break;
      case Phase::kPush: {
        if (std::abs(across) > kLateralSlip || along > -contact + 0.01) {
          phase_ = Phase::kRetreat;
          desired = {tip[0], tip[1], kHoverHeight};
          break;
        }
        const double depth = distance > kDone ? std::min(kPushDepth, distance) : -0.01;
        desired = {block[0] - (contact - depth) * ux, block[1] - (contact - depth) * uy,
                   kPushHeight};
        break;
      }
      case Phase::kRetreat:
        desired = {command_[0], command_[1], kHoverHeight};
        if (tip[2] > kHoverHeight - 0.02) phase_ = Phase::kApproach;
        break;
    }
    policies::scripted::MoveToward(command_, desired, kMaxSpeed * dt_);

    // Paddle face normal (tool x) along the push line, tool z pointing down; the paddle is
    // symmetric, so pick the sign that turns the wrist least.
    const double* xmat = data.site_xmat + 9 * arm_.site;
    double nx = ux, ny = uy;
    if (xmat[0] * nx + xmat[3] * ny < 0) {
      nx = -nx;
      ny = -ny;
    }
    const double mat[9] = {nx, ny, 0, ny, -nx, 0, 0, 0, -1};  // columns x, y, z (row-major)
    policies::scripted::IkTarget target;
    target.pos = command_;
    mju_mat2Quat(target.quat.data(), mat);
    target.use_orientation = true;
    if (arm_.cartesian != nullptr) {  // the cartesian group's controller feeds gravity forward
      DriveArm(arm_, data, target, StartRow(observation, chunk));
      return;
    }
    arm_.Solve(data, target);

    // Gravity (and Coriolis) feed-forward: the servo's steady offset is qfrc_bias / kp.
    for (std::size_t j = 0; j < ctrl_.size(); ++j) {
      ctrl_[j] = arm_.q[j] + data.qfrc_bias[arm_.dofs[j]] / kp_[j];
    }
    WriteArm(arm_, ctrl_, StartRow(observation, chunk));
  }

 private:
  enum class Phase { kApproach, kDescend, kPush, kRetreat };

  policies::scripted::ExpertArm arm_;
  int block_, goal_mocap_;
  double block_half_;  // the block's half edge (task.yaml objects.block.size_m)
  double dt_;
  std::vector<double> kp_, ctrl_;
  bool started_ = false;
  Phase phase_ = Phase::kApproach;
  Vec3 command_{};
};

}  // namespace

std::unique_ptr<policies::Policy> CreateExpert(const policies::PolicyContext& context) {
  return std::make_unique<PushExpert>(context);
}

}  // namespace rsim::embodiments::ur5e::push_to_target
