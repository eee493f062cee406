#include "policies/scripted/so100_follower_expert.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "manifest/error.h"
#include "policies/scripted/ik.h"

namespace rsim::policies::scripted {
namespace {

using Vec3 = std::array<double, 3>;
using Quat = std::array<double, 4>;

constexpr const char* kName = "scripted_pick_lift";
constexpr std::array<const char*, 5> kArmJoints = {"shoulder_pan", "shoulder_lift", "elbow_flex",
                                                   "wrist_flex", "wrist_roll"};
constexpr const char* kGripperJoint = "gripper";
constexpr double kJawOpen = 1.0;  // rad: about 6 cm between the pads
constexpr double kJawClosed =
    -0.17;                       // rad: near the lower limit (squeezes what is between the jaws)
constexpr double kAbove = 0.06;  // m above the grasp point for the approach
constexpr double kGraspAbove = 0.003;  // site above the cube centre at the grasp
constexpr double kLift = 0.08;         // m

// Site orientation with jaw axes x (closing direction) and y (pointing back up the jaw) in world
// coordinates.
Quat QuatFromAxes(const Vec3& x, const Vec3& y) {
  const Vec3 z = {x[1] * y[2] - x[2] * y[1], x[2] * y[0] - x[0] * y[2], x[0] * y[1] - x[1] * y[0]};
  const double mat[9] = {x[0], y[0], z[0], x[1], y[1], z[1], x[2], y[2], z[2]};
  Quat q;
  mju_mat2Quat(q.data(), mat);
  return q;
}

struct Waypoint {
  double time = 0;  // s since the episode's first action
  Vec3 pos{};
  Quat quat{1, 0, 0, 0};
  double jaw = 0;  // rad
};

class PickLiftExpert : public Policy {
 public:
  explicit PickLiftExpert(const PolicyContext& context)
      : model_(context.model),
        actions_(context.actions),
        control_hz_(context.task.control_hz > 0 ? context.task.control_hz : 30.0),
        site_(mj_name2id(&model_, mjOBJ_SITE, "gripper_site")),
        cube_(mj_name2id(&model_, mjOBJ_BODY, "cube")) {
    if (site_ < 0) throw Error(std::string(kName) + ": the scene has no site 'gripper_site'");
    if (cube_ < 0) throw Error(std::string(kName) + ": the scene has no body 'cube'");
    std::vector<int> dofs;
    for (const char* joint : kArmJoints) {
      const std::size_t i = FindDof(joint);
      arm_index_.push_back(i);
      arm_qpos_.push_back(actions_.dofs()[i].qpos_address);
      dofs.push_back(actions_.dofs()[i].dof_address);
    }
    gripper_index_ = FindDof(kGripperJoint);
    q_.assign(dofs.size(), 0.0);
    ik_ = std::make_unique<SiteIk>(model_, site_, dofs);
  }

  void Reset(std::uint64_t /*seed*/) override { planned_ = false; }

  void Act(const Observation& observation, ActionChunk& chunk) override {
    if (observation.privileged == nullptr) {
      throw Error(std::string(kName) + ": needs the simulator state (Observation::privileged); " +
                  "scripted experts run only inside rsim's own rollouts");
    }
    const mjData& data = *observation.privileged;
    if (!planned_) {
      for (std::size_t j = 0; j < q_.size(); ++j) q_[j] = data.qpos[arm_qpos_[j]];
      Plan(data);
      start_step_ = observation.step;
      planned_ = true;
    }
    // Aim at where the arm should be at the end of this control step.
    const double time = (observation.step - start_step_ + 1) / control_hz_;
    const Waypoint target = At(time);
    IkTarget ik_target;
    ik_target.pos = target.pos;
    ik_target.quat = target.quat;
    ik_target.use_orientation = true;
    ik_->Solve(data, ik_target, q_);

    chunk.Resize(1, static_cast<int>(actions_.dim()));
    std::span<double> row = chunk.Row(0);
    for (std::size_t i = 0; i < row.size(); ++i) {
      row[i] = i < observation.state.size() ? observation.state[i] : 0.0;
    }
    for (std::size_t j = 0; j < q_.size(); ++j) {
      row[arm_index_[j]] = actions_.ToAction(arm_index_[j], q_[j]);
    }
    row[gripper_index_] = actions_.ToAction(gripper_index_, target.jaw);
  }

 private:
  std::size_t FindDof(const char* joint) const {
    for (std::size_t i = 0; i < actions_.dofs().size(); ++i) {
      if (actions_.dofs()[i].joint == joint) return i;
    }
    throw Error(std::string(kName) + ": the action map has no DoF for joint '" + joint +
                "'; this expert needs the so100_follower 6-D joint-position action");
  }

  void Plan(const mjData& data) {
    const Vec3 cube = {data.xpos[3 * cube_], data.xpos[3 * cube_ + 1], data.xpos[3 * cube_ + 2]};
    // The cube's yaw, from its x axis.
    const double* m = data.xmat + 9 * cube_;
    const double yaw = std::atan2(m[3], m[0]);
    // The jaw's natural closing direction at this pan angle is the direction from the pan axis
    // to the cube turned by +90 deg; pick the cube face normal nearest to it.
    const int pan = model_.dof_jntid[actions_.dofs()[arm_index_[0]].dof_address];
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
    const Quat grasp = QuatFromAxes({std::cos(best), std::sin(best), 0}, {0, 0, 1});

    Waypoint start;
    start.pos = {data.site_xpos[3 * site_], data.site_xpos[3 * site_ + 1],
                 data.site_xpos[3 * site_ + 2]};
    mju_mat2Quat(start.quat.data(), data.site_xmat + 9 * site_);
    start.jaw = data.qpos[actions_.dofs()[gripper_index_].qpos_address];
    const Vec3 at = {cube[0], cube[1], cube[2] + kGraspAbove};
    const Vec3 above = {at[0], at[1], at[2] + kAbove};
    const Vec3 lifted = {at[0], at[1], at[2] + kLift};
    waypoints_ = {start,
                  {1.0, above, grasp, kJawOpen},
                  {1.8, at, grasp, kJawOpen},
                  {2.3, at, grasp, kJawClosed},
                  {2.5, at, grasp, kJawClosed},
                  {3.5, lifted, grasp, kJawClosed}};
  }

  // The waypoints interpolated at `time`; held before the first and after the last.
  Waypoint At(double time) const {
    if (time <= waypoints_.front().time) return waypoints_.front();
    for (std::size_t i = 1; i < waypoints_.size(); ++i) {
      const Waypoint& b = waypoints_[i];
      if (time > b.time) continue;
      const Waypoint& a = waypoints_[i - 1];
      const double span = b.time - a.time;
      const double s = span > 0 ? (time - a.time) / span : 1.0;
      Waypoint w;
      w.time = time;
      for (int k = 0; k < 3; ++k) w.pos[k] = a.pos[k] + s * (b.pos[k] - a.pos[k]);
      double velocity[3];
      mju_subQuat(velocity, b.quat.data(), a.quat.data());
      w.quat = a.quat;
      mju_quatIntegrate(w.quat.data(), velocity, s);
      w.jaw = a.jaw + s * (b.jaw - a.jaw);
      return w;
    }
    return waypoints_.back();
  }

  const mjModel& model_;
  const sim::ActionMap& actions_;
  double control_hz_;
  int site_, cube_;
  std::vector<std::size_t> arm_index_;
  std::vector<int> arm_qpos_;
  std::size_t gripper_index_ = 0;
  std::unique_ptr<SiteIk> ik_;
  std::vector<double> q_;
  std::vector<Waypoint> waypoints_;
  bool planned_ = false;
  int start_step_ = 0;
};

}  // namespace

std::unique_ptr<Policy> CreateSo100PickLiftExpert(const PolicyContext& context) {
  return std::make_unique<PickLiftExpert>(context);
}

}  // namespace rsim::policies::scripted
