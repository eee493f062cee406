#include "policies/scripted/google_robot_expert.h"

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

constexpr char kName[] = "scripted_pick_can";
constexpr double kCanHalfHeight = 0.061;  // task.yaml objects.can.height_m / 2
constexpr double kAbove = 0.10;           // reach: TCP this far above the can's top
constexpr double kGraspBelowCentre = 0.01;
constexpr double kLiftBy = 0.15;
constexpr double kMaxSpeed = 0.15;  // m/s of the commanded TCP
constexpr int kCloseSteps = 3;
constexpr int kReachMaxSteps = 20;
constexpr int kDescendMaxSteps = 10;
constexpr double kOpen = 1.0, kClosed = 0.0;
// Joint frictionloss (1 N m) over the soft servos (kp 10-40) leaves a dead band of up to 0.1 rad.
// Once the commanded TCP stops, the expert integrates the joint error into a bias added to the
// targets (gain per control step, clamped); the bias restarts at every phase change.
constexpr double kBiasGain = 0.6;
constexpr double kBiasLimit = 0.3;

class PickCanExpert : public Policy {
 public:
  explicit PickCanExpert(const PolicyContext& context)
      : model_(context.model),
        actions_(context.actions),
        dt_(1.0 / (context.task.control_hz > 0 ? context.task.control_hz : 3.0)) {
    site_ = mj_name2id(&model_, mjOBJ_SITE, "tcp");
    if (site_ < 0) throw Error(std::string(kName) + ": the scene has no site 'tcp'");
    const int can_joint = mj_name2id(&model_, mjOBJ_JOINT, "can_joint");
    if (can_joint < 0) throw Error(std::string(kName) + ": the scene has no joint 'can_joint'");
    can_ = model_.jnt_bodyid[can_joint];
    std::vector<int> dofs;
    int grippers = 0;
    for (std::size_t i = 0; i < actions_.dofs().size(); ++i) {
      const sim::DofMap& dof = actions_.dofs()[i];
      if (dof.is_gripper) {
        gripper_index_ = i;
        ++grippers;
        continue;
      }
      arm_index_.push_back(i);
      qpos_.push_back(dof.qpos_address);
      dofs.push_back(dof.dof_address);
    }
    if (dofs.size() != 7 || grippers != 1) {
      throw Error(std::string(kName) + ": expected 7 arm DoFs and one gripper DoF; got " +
                  std::to_string(dofs.size()) + " and " + std::to_string(grippers));
    }
    ik_ = std::make_unique<SiteIk>(model_, site_, dofs);
    q_.assign(dofs.size(), 0.0);
  }

  void Reset(std::uint64_t /*seed*/) override { started_ = false; }

  void Act(const Observation& observation, ActionChunk& chunk) override {
    if (observation.privileged == nullptr) {
      throw Error(std::string(kName) +
                  ": needs the simulator state (Observation::privileged); scripted experts run "
                  "only inside rsim's own rollouts");
    }
    const mjData& data = *observation.privileged;
    const Vec3 tcp = Get(data.site_xpos + 3 * site_);
    const Vec3 can = Get(data.xpos + 3 * can_);
    if (!started_) {
      for (std::size_t j = 0; j < q_.size(); ++j) q_[j] = data.qpos[qpos_[j]];
      command_ = tcp;
      phase_ = Phase::kReach;
      phase_steps_ = 0;
      bias_.assign(q_.size(), 0.0);
      started_ = true;
    }
    Vec3 desired = command_;
    double gripper = kOpen;
    const Vec3 above = {can[0], can[1], can[2] + kCanHalfHeight + kAbove};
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
    const double limit = kMaxSpeed * dt_;
    const double length = Distance(desired, command_);
    const double s = length > limit ? limit / length : 1.0;
    for (int i = 0; i < 3; ++i) command_[i] += s * (desired[i] - command_[i]);
    const bool settled = length < 1e-9;

    // Gripper pointing down with its fingers closing along world y: the arm's natural downward
    // pose (every pitch joint summing to pi, the rolls at zero). Columns x, y, z.
    const double mat[9] = {-1, 0, 0, 0, 1, 0, 0, 0, -1};
    IkTarget target;
    target.pos = command_;
    mju_mat2Quat(target.quat.data(), mat);
    target.use_orientation = true;
    ik_->Solve(data, target, q_);
    for (std::size_t j = 0; j < q_.size(); ++j) {
      if (settled) bias_[j] += kBiasGain * (q_[j] - data.qpos[qpos_[j]]);
      bias_[j] = std::clamp(bias_[j], -kBiasLimit, kBiasLimit);
    }

    chunk.Resize(1, static_cast<int>(actions_.dim()));
    std::span<double> row = chunk.Row(0);
    for (std::size_t j = 0; j < arm_index_.size(); ++j) {
      row[arm_index_[j]] = actions_.ToAction(arm_index_[j], q_[j] + bias_[j]);
    }
    row[gripper_index_] = gripper;
  }

 private:
  enum class Phase { kReach, kDescend, kClose, kLift };

  void Enter(Phase phase) {
    phase_ = phase;
    phase_steps_ = 0;
    std::fill(bias_.begin(), bias_.end(), 0.0);
  }
  static Vec3 Get(const double* p) { return {p[0], p[1], p[2]}; }
  static double Distance(const Vec3& a, const Vec3& b) {
    return std::sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) +
                     (a[2] - b[2]) * (a[2] - b[2]));
  }

  const mjModel& model_;
  const sim::ActionMap& actions_;
  double dt_;
  int site_ = -1, can_ = -1;
  std::vector<std::size_t> arm_index_;
  std::size_t gripper_index_ = 0;
  std::vector<int> qpos_;
  std::unique_ptr<SiteIk> ik_;
  std::vector<double> q_, bias_;
  bool started_ = false;
  Phase phase_ = Phase::kReach;
  int phase_steps_ = 0;
  Vec3 command_{}, hold_{};
};

}  // namespace

std::unique_ptr<Policy> CreatePickCanExpert(const PolicyContext& context) {
  return std::make_unique<PickCanExpert>(context);
}

}  // namespace rsim::policies::scripted
