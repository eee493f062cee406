#include "policies/scripted/ur_expert.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <string>
#include <vector>

#include "manifest/error.h"
#include "policies/scripted/ik.h"

namespace rsim::policies::scripted {
namespace {

using Vec3 = std::array<double, 3>;

constexpr char kName[] = "scripted_push_to_target";
constexpr double kBlockHalf = 0.025;    // the block's half edge (task.yaml objects.block)
constexpr double kPaddleHalf = 0.006;   // the paddle's half thickness along the push axis
constexpr double kStandOff = 0.05;      // approach point behind the block's back face
constexpr double kHoverHeight = 0.10;   // pusher centre height while travelling
constexpr double kPushHeight = 0.027;   // pusher centre height while pushing
constexpr double kPushDepth = 0.02;     // how far inside the block the push target sits
constexpr double kMaxSpeed = 0.4;       // m/s of the commanded target
constexpr double kLateralSlip = 0.025;  // m off the push line before re-approaching
constexpr double kDone = 0.008;         // m from the goal: stop pushing

class PushExpert : public Policy {
 public:
  explicit PushExpert(const PolicyContext& context)
      : model_(context.model),
        actions_(context.actions),
        dt_(1.0 / (context.task.control_hz > 0 ? context.task.control_hz : 20.0)) {
    site_ = mj_name2id(&model_, mjOBJ_SITE, "pusher");
    if (site_ < 0) throw Error(std::string(kName) + ": the scene has no site 'pusher'");
    const int block_joint = mj_name2id(&model_, mjOBJ_JOINT, "block_joint");
    if (block_joint < 0) throw Error(std::string(kName) + ": the scene has no joint 'block_joint'");
    block_ = model_.jnt_bodyid[block_joint];
    const int goal = mj_name2id(&model_, mjOBJ_BODY, "goal");
    goal_mocap_ = goal < 0 ? -1 : model_.body_mocapid[goal];
    if (goal_mocap_ < 0) throw Error(std::string(kName) + ": the scene has no mocap body 'goal'");
    std::vector<int> dofs;
    for (const sim::DofMap& dof : actions_.dofs()) {
      if (dof.is_gripper) continue;
      dofs.push_back(dof.dof_address);
      qpos_.push_back(dof.qpos_address);
      const double kp = model_.actuator_gainprm[dof.actuator_id * mjNGAIN];
      kp_.push_back(kp > 0 ? kp : 1.0);
    }
    if (dofs.size() != 6 || actions_.dim() != 6) {
      throw Error(std::string(kName) + ": expected one 6-DoF arm action group; got " +
                  std::to_string(actions_.dim()) + " action DoFs");
    }
    ik_ = std::make_unique<SiteIk>(model_, site_, dofs);
    q_.assign(6, 0.0);
  }

  void Reset(std::uint64_t /*seed*/) override { started_ = false; }

  void Act(const Observation& observation, ActionChunk& chunk) override {
    if (observation.privileged == nullptr) {
      throw Error(std::string(kName) +
                  ": needs the simulator state (Observation::privileged); scripted experts run "
                  "only inside rsim's own rollouts");
    }
    const mjData& data = *observation.privileged;
    const Vec3 tip = Get(data.site_xpos + 3 * site_);
    if (!started_) {
      for (std::size_t j = 0; j < q_.size(); ++j) q_[j] = data.qpos[qpos_[j]];
      command_ = tip;
      phase_ = Phase::kApproach;
      started_ = true;
    }
    const Vec3 block = Get(data.xpos + 3 * block_);
    const Vec3 goal = Get(data.mocap_pos + 3 * goal_mocap_);
    double ux = goal[0] - block[0], uy = goal[1] - block[1];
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
    const double contact = kBlockHalf + kPaddleHalf;  // paddle centre when the faces touch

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
    // The commanded target moves towards the desired one at a bounded speed.
    Vec3 step = {desired[0] - command_[0], desired[1] - command_[1], desired[2] - command_[2]};
    const double length = std::sqrt(step[0] * step[0] + step[1] * step[1] + step[2] * step[2]);
    const double limit = kMaxSpeed * dt_;
    const double s = length > limit ? limit / length : 1.0;
    for (int i = 0; i < 3; ++i) command_[i] += s * step[i];

    // Paddle face normal (tool x) along the push line, tool z pointing down; the paddle is
    // symmetric, so pick the sign that turns the wrist least.
    const double* xmat = data.site_xmat + 9 * site_;
    double nx = ux, ny = uy;
    if (xmat[0] * nx + xmat[3] * ny < 0) {
      nx = -nx;
      ny = -ny;
    }
    const double mat[9] = {nx, ny, 0, ny, -nx, 0, 0, 0, -1};  // columns x, y, z (row-major)
    IkTarget target;
    target.pos = command_;
    mju_mat2Quat(target.quat.data(), mat);
    target.use_orientation = true;
    ik_->Solve(data, target, q_);

    chunk.Resize(1, 6);
    std::span<double> row = chunk.Row(0);
    const std::vector<sim::DofMap>& dofs = actions_.dofs();
    for (std::size_t j = 0; j < 6; ++j) {
      // Gravity (and Coriolis) feed-forward: the servo's steady offset is qfrc_bias / kp.
      const double ctrl = q_[j] + data.qfrc_bias[dofs[j].dof_address] / kp_[j];
      row[j] = actions_.ToAction(j, ctrl);
    }
  }

 private:
  enum class Phase { kApproach, kDescend, kPush, kRetreat };

  static Vec3 Get(const double* p) { return {p[0], p[1], p[2]}; }

  const mjModel& model_;
  const sim::ActionMap& actions_;
  double dt_;
  int site_ = -1, block_ = -1, goal_mocap_ = -1;
  std::vector<int> qpos_;
  std::vector<double> kp_;
  std::unique_ptr<SiteIk> ik_;
  std::vector<double> q_;
  bool started_ = false;
  Phase phase_ = Phase::kApproach;
  Vec3 command_{};
};

}  // namespace

std::unique_ptr<Policy> CreatePushToTargetExpert(const PolicyContext& context) {
  return std::make_unique<PushExpert>(context);
}

}  // namespace rsim::policies::scripted
