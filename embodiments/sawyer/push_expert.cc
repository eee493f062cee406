// The Sawyer's push expert. On the first Act of an episode it reads the puck and the goal and
// moves the pusher tip (`tcp`, pointing straight down) to a point behind the puck on the goal's
// far side: first above it, then down to push height. From then on it pushes closed-loop: every
// step it re-reads the puck, aims the tip a little into the puck's back along the current
// puck-to-goal line (so a puck drifting sideways is steered back), moves that target at a
// bounded speed and stops once the puck is on the goal. Joint targets come from IK over the
// seven arm joints through the 7-D joint-position action, or the tip's pose through the
// cartesian_delta group when a skill binds that instead.

#include <algorithm>
#include <cmath>

#include "policies/scripted/expert.h"

namespace rsim::embodiments::sawyer::push {
namespace {

using policies::scripted::Vec3;

// Puck radius 0.025 + pusher radius 0.015: the centres' distance at contact.
constexpr double kContact = 0.04;
constexpr double kBehind = kContact + 0.04;  // start 4 cm clear of the puck
constexpr double kDepth = 0.015;             // push target this far into the puck
constexpr double kPushZ = 0.03;              // tcp height while pushing (tip 1.5 cm up)
constexpr double kApproachZ = 0.12;
constexpr double kAboveTime = 1.2;      // s
constexpr double kDownTime = 1.8;       // s
constexpr double kPushSpeed = 0.12;     // m/s of the push target
constexpr double kStopDistance = 0.01;  // puck centre to goal

class PushExpert : public policies::scripted::ScriptedExpert {
 public:
  explicit PushExpert(const policies::PolicyContext& context)
      : ScriptedExpert(context, "scripted_push"),
        arm_(BindArm("tcp", {.count = 7}, "the Sawyer's 7 arm DoFs")),
        puck_(Require(mjOBJ_BODY, "puck")),
        goal_(RequireMocap("goal")) {
    // Pointing straight down: tool x = world -x, y = world +y, z = world -z (the home pose's).
    const double down[9] = {-1, 0, 0, 0, 1, 0, 0, 0, -1};
    mju_mat2Quat(target_.quat.data(), down);
    target_.use_orientation = true;
  }

  void Reset(std::uint64_t /*seed*/) override { planned_ = false; }

  void Act(const policies::Observation& observation, policies::ActionChunk& chunk) override {
    const mjData& data = Privileged(observation);
    if (!planned_) {
      arm_.LoadJoints(data);
      start_ = policies::scripted::SitePos(data, arm_.site);
      const Vec3 puck = policies::scripted::BodyPos(data, puck_);
      const Vec3 u = Direction(data, puck);
      for (int k = 0; k < 2; ++k) behind_[k] = puck[k] - kBehind * u[k];
      behind_[2] = kPushZ;
      planned_ = true;
      start_step_ = observation.step;
    }
    const double time = (observation.step - start_step_ + 1) / control_hz();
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
      const Vec3 puck = policies::scripted::BodyPos(data, puck_);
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
      policies::scripted::MoveToward(push_target_, desired, kPushSpeed / control_hz());
      goal_pos = push_target_;
    }
    target_.pos = goal_pos;
    DriveArm(arm_, data, target_, StartRow(observation, chunk));
  }

 private:
  // Unit vector in the table plane from the puck to the goal.
  Vec3 Direction(const mjData& data, const Vec3& puck) const {
    const double* g = data.mocap_pos + 3 * goal_;
    const double dx = g[0] - puck[0], dy = g[1] - puck[1];
    const double n = std::max(std::hypot(dx, dy), 1e-9);
    return {dx / n, dy / n, 0};
  }

  policies::scripted::ExpertArm arm_;
  int puck_, goal_;
  policies::scripted::IkTarget target_;
  Vec3 start_{}, behind_{}, push_target_{};
  bool planned_ = false, pushing_ = false;
  int start_step_ = 0;
};

}  // namespace

std::unique_ptr<policies::Policy> CreateExpert(const policies::PolicyContext& context) {
  return std::make_unique<PushExpert>(context);
}

}  // namespace rsim::embodiments::sawyer::push
