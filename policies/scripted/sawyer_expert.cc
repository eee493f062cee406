#include "policies/scripted/sawyer_expert.h"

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

class PushExpert : public Policy {
 public:
  explicit PushExpert(const PolicyContext& context)
      : model_(context.model),
        actions_(context.actions),
        control_hz_(context.task.control_hz > 0 ? context.task.control_hz : 80.0),
        site_(Require(mjOBJ_SITE, "tcp")),
        puck_(Require(mjOBJ_BODY, "puck")),
        goal_(model_.body_mocapid[Require(mjOBJ_BODY, "goal")]) {
    if (goal_ < 0) throw Error("scripted_push: the scene's body 'goal' is not a mocap body");
    std::vector<int> dofs;
    for (std::size_t i = 0; i < actions_.dofs().size(); ++i) {
      const sim::DofMap& dof = actions_.dofs()[i];
      if (dof.is_gripper) continue;
      arm_index_.push_back(i);
      arm_qpos_.push_back(dof.qpos_address);
      dofs.push_back(dof.dof_address);
    }
    if (dofs.size() != 7) {
      throw Error("scripted_push: needs the Sawyer's 7 arm DoFs in the action (found " +
                  std::to_string(dofs.size()) + ")");
    }
    ik_ = std::make_unique<SiteIk>(model_, site_, dofs);
    q_.assign(dofs.size(), 0.0);
    // Pointing straight down: tool x = world -x, y = world +y, z = world -z (the home pose's).
    const double down[9] = {-1, 0, 0, 0, 1, 0, 0, 0, -1};
    mju_mat2Quat(target_.quat.data(), down);
    target_.use_orientation = true;
  }

  void Reset(std::uint64_t /*seed*/) override { planned_ = false; }

  void Act(const Observation& observation, ActionChunk& chunk) override {
    if (observation.privileged == nullptr) {
      throw Error(
          "scripted_push: needs the simulator state (Observation::privileged); scripted experts "
          "run only inside rsim's own rollouts");
    }
    const mjData& data = *observation.privileged;
    if (!planned_) {
      for (std::size_t j = 0; j < q_.size(); ++j) q_[j] = data.qpos[arm_qpos_[j]];
      mju_copy3(start_.data(), data.site_xpos + 3 * site_);
      const Vec3 puck = Puck(data);
      const Vec3 u = Direction(data, puck);
      for (int k = 0; k < 2; ++k) behind_[k] = puck[k] - kBehind * u[k];
      behind_[2] = kPushZ;
      planned_ = true;
      start_step_ = observation.step;
    }
    const double time = (observation.step - start_step_ + 1) / control_hz_;
    Vec3 goal_pos;
    if (time < kAboveTime) {  // above the point behind the puck
      const double s = time / kAboveTime;
      const Vec3 above = {behind_[0], behind_[1], kApproachZ};
      for (int k = 0; k < 3; ++k) goal_pos[k] = start_[k] + s * (above[k] - start_[k]);
      pushing_ = false;
    } else if (time < kDownTime) {  // down to push height
      const double s = (time - kAboveTime) / (kDownTime - kAboveTime);
      goal_pos = {behind_[0], behind_[1], kApproachZ + s * (kPushZ - kApproachZ)};
      pushing_ = false;
    } else {  // closed-loop push
      if (!pushing_) {
        push_target_ = behind_;
        pushing_ = true;
      }
      const Vec3 puck = Puck(data);
      const double* g = data.mocap_pos + 3 * goal_;
      const double remaining = std::hypot(g[0] - puck[0], g[1] - puck[1]);
      Vec3 desired = push_target_;
      if (remaining > kStopDistance) {
        const Vec3 u = Direction(data, puck);
        // Into the puck's back by kDepth along the line to the goal, never past the goal.
        const double depth = std::min(kDepth, remaining);
        for (int k = 0; k < 2; ++k) desired[k] = puck[k] - (kContact - depth) * u[k];
        desired[2] = kPushZ;
      }
      Vec3 step;
      for (int k = 0; k < 3; ++k) step[k] = desired[k] - push_target_[k];
      const double n = std::sqrt(step[0] * step[0] + step[1] * step[1] + step[2] * step[2]);
      const double limit = kPushSpeed / control_hz_;
      const double scale = n > limit ? limit / n : 1.0;
      for (int k = 0; k < 3; ++k) push_target_[k] += scale * step[k];
      goal_pos = push_target_;
    }
    target_.pos = goal_pos;
    ik_->Solve(data, target_, q_);
    chunk.Resize(1, static_cast<int>(actions_.dim()));
    std::span<double> row = chunk.Row(0);
    for (std::size_t i = 0; i < row.size(); ++i) {
      row[i] = i < observation.state.size() ? observation.state[i] : 0.0;
    }
    for (std::size_t j = 0; j < q_.size(); ++j) {
      row[arm_index_[j]] = actions_.ToAction(arm_index_[j], q_[j]);
    }
  }

 private:
  // Puck radius 0.025 + pusher radius 0.015: the centres' distance at contact.
  static constexpr double kContact = 0.04;
  static constexpr double kBehind = kContact + 0.04;  // start 4 cm clear of the puck
  static constexpr double kDepth = 0.015;             // push target this far into the puck
  static constexpr double kPushZ = 0.03;              // tcp height while pushing (tip 1.5 cm up)
  static constexpr double kApproachZ = 0.12;
  static constexpr double kAboveTime = 1.2;      // s
  static constexpr double kDownTime = 1.8;       // s
  static constexpr double kPushSpeed = 0.12;     // m/s of the push target
  static constexpr double kStopDistance = 0.01;  // puck centre to goal

  int Require(int type, const char* name) const {
    const int id = mj_name2id(&model_, type, name);
    if (id < 0) {
      throw Error(std::string("scripted_push: the scene has no ") + mju_type2Str(type) + " '" +
                  name + "'");
    }
    return id;
  }

  Vec3 Puck(const mjData& data) const {
    return {data.xpos[3 * puck_], data.xpos[3 * puck_ + 1], data.xpos[3 * puck_ + 2]};
  }

  // Unit vector in the table plane from the puck to the goal.
  Vec3 Direction(const mjData& data, const Vec3& puck) const {
    const double* g = data.mocap_pos + 3 * goal_;
    const double dx = g[0] - puck[0], dy = g[1] - puck[1];
    const double n = std::max(std::hypot(dx, dy), 1e-9);
    return {dx / n, dy / n, 0};
  }

  const mjModel& model_;
  const sim::ActionMap& actions_;
  double control_hz_;
  int site_, puck_, goal_;
  std::vector<std::size_t> arm_index_;
  std::vector<int> arm_qpos_;
  std::unique_ptr<SiteIk> ik_;
  std::vector<double> q_;
  IkTarget target_;
  Vec3 start_{}, behind_{}, push_target_{};
  bool planned_ = false, pushing_ = false;
  int start_step_ = 0;
};

}  // namespace

std::unique_ptr<Policy> CreateSawyerPushExpert(const PolicyContext& context) {
  return std::make_unique<PushExpert>(context);
}

}  // namespace rsim::policies::scripted
