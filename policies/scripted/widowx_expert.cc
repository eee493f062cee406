#include "policies/scripted/widowx_expert.h"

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

constexpr const char* kName = "scripted_put_on_towel";
constexpr std::array<const char*, 6> kArmJoints = {"waist",        "shoulder",    "elbow",
                                                   "forearm_roll", "wrist_angle", "wrist_rotate"};
constexpr const char* kGripperJoint = "gripper";
constexpr double kOpen = 1.0;
constexpr double kClosed = 0.0;
constexpr double kGraspAbove = 0.002;  // site above the spoon centre at the grasp
constexpr double kClearance = 0.004;   // spoon bottom above the towel top at the release
constexpr double kHover = 0.08;        // m above the grasp for the approach and the lift
constexpr double kPlaceHover = 0.06;   // m above the release point for the approach

// The site orientation whose x (pointing) and y (closing) axes are `x` and `y` in world
// coordinates.
Quat QuatFromAxes(const Vec3& x, const Vec3& y) {
  const Vec3 z = {x[1] * y[2] - x[2] * y[1], x[2] * y[0] - x[0] * y[2], x[0] * y[1] - x[1] * y[0]};
  const double mat[9] = {x[0], y[0], z[0], x[1], y[1], z[1], x[2], y[2], z[2]};
  Quat q;
  mju_mat2Quat(q.data(), mat);
  return q;
}

// Pointing straight down with the closing axis at `angle` about world z.
Quat Down(double angle) { return QuatFromAxes({0, 0, -1}, {std::cos(angle), std::sin(angle), 0}); }

struct Waypoint {
  double time = 0;  // s since the episode's first action
  Vec3 pos{};
  Quat quat{1, 0, 0, 0};
  double gripper = 0;  // normalised: 0 closed, 1 open
};

class PutOnTowelExpert : public Policy {
 public:
  explicit PutOnTowelExpert(const PolicyContext& context)
      : model_(context.model),
        actions_(context.actions),
        control_hz_(context.task.control_hz > 0 ? context.task.control_hz : 5.0),
        site_(mj_name2id(&model_, mjOBJ_SITE, "gripper_site")),
        spoon_(mj_name2id(&model_, mjOBJ_GEOM, "spoon")),
        towel_(mj_name2id(&model_, mjOBJ_GEOM, "towel")) {
    if (site_ < 0) throw Error(std::string(kName) + ": the scene has no site 'gripper_site'");
    if (spoon_ < 0 || towel_ < 0) {
      throw Error(std::string(kName) + ": the scene needs geoms 'spoon' and 'towel'");
    }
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
    row[gripper_index_] = std::clamp(target.gripper, kClosed, kOpen);
  }

 private:
  std::size_t FindDof(const char* joint) const {
    for (std::size_t i = 0; i < actions_.dofs().size(); ++i) {
      if (actions_.dofs()[i].joint == joint) return i;
    }
    throw Error(std::string(kName) + ": the action map has no DoF for joint '" + joint +
                "'; this expert needs the widowx arm (group 1) and gripper (group 2) actions");
  }

  // The closing-axis angle (about world z) across an object whose long axis is at `yaw`, of the
  // two the one nearer the arm's natural closing direction at (x, y) (the direction from the
  // waist axis turned by +90 deg).
  double ClosingAngle(double x, double y, double yaw, const mjData& data) const {
    const int waist = model_.dof_jntid[actions_.dofs()[arm_index_[0]].dof_address];
    const double natural =
        std::atan2(y - data.xanchor[3 * waist + 1], x - data.xanchor[3 * waist]) +
        std::numbers::pi / 2;
    const double across = yaw + std::numbers::pi / 2;
    const double flipped = across + std::numbers::pi;
    return std::abs(std::remainder(across - natural, 2 * std::numbers::pi)) <=
                   std::abs(std::remainder(flipped - natural, 2 * std::numbers::pi))
               ? across
               : flipped;
  }

  void Plan(const mjData& data) {
    const int spoon_body = model_.geom_bodyid[spoon_];
    const int towel_body = model_.geom_bodyid[towel_];
    const double* s = data.xpos + 3 * spoon_body;
    const double* t = data.xpos + 3 * towel_body;
    const double* m = data.xmat + 9 * spoon_body;
    const double spoon_yaw = std::atan2(m[3], m[0]);  // of its long (body x) axis
    const int waist = model_.dof_jntid[actions_.dofs()[arm_index_[0]].dof_address];
    const double* w = data.xanchor + 3 * waist;
    const double spoon_bearing = std::atan2(s[1] - w[1], s[0] - w[0]);
    const double towel_bearing = std::atan2(t[1] - w[1], t[0] - w[0]);

    const double grasp_angle = ClosingAngle(s[0], s[1], spoon_yaw, data);
    // The hand keeps its angle to the arm while the waist turns to the towel.
    const double place_angle = grasp_angle + (towel_bearing - spoon_bearing);
    const Quat grasp = Down(grasp_angle);
    const Quat place = Down(place_angle);

    Waypoint start;
    start.pos = {data.site_xpos[3 * site_], data.site_xpos[3 * site_ + 1],
                 data.site_xpos[3 * site_ + 2]};
    mju_mat2Quat(start.quat.data(), data.site_xmat + 9 * site_);
    const sim::DofMap& gripper = actions_.dofs()[gripper_index_];
    start.gripper = (data.qpos[gripper.qpos_address] - gripper.offset) / gripper.scale;

    const Vec3 at = {s[0], s[1], s[2] + kGraspAbove};
    const Vec3 up = {at[0], at[1], at[2] + kHover};
    // Release: the spoon's centre over the towel's, its bottom kClearance above the towel top.
    const double towel_top = t[2] + model_.geom_size[3 * towel_ + 2];
    const double spoon_half = model_.geom_size[3 * spoon_ + 2];
    const Vec3 drop = {t[0], t[1], towel_top + spoon_half + kClearance + kGraspAbove};
    const Vec3 over = {drop[0], drop[1], drop[2] + kPlaceHover};
    const Vec3 away = {drop[0], drop[1], drop[2] + kHover};
    waypoints_ = {start,
                  {1.6, up, grasp, kOpen},
                  {2.6, at, grasp, kOpen},
                  {3.4, at, grasp, kClosed},
                  {3.6, at, grasp, kClosed},
                  {4.6, up, grasp, kClosed},
                  {6.4, over, place, kClosed},
                  {7.4, drop, place, kClosed},
                  {8.0, drop, place, kOpen},
                  {9.0, away, place, kOpen}};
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
      w.gripper = a.gripper + s * (b.gripper - a.gripper);
      return w;
    }
    return waypoints_.back();
  }

  const mjModel& model_;
  const sim::ActionMap& actions_;
  double control_hz_;
  int site_, spoon_, towel_;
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

std::unique_ptr<Policy> CreateWidowxPutOnTowelExpert(const PolicyContext& context) {
  return std::make_unique<PutOnTowelExpert>(context);
}

}  // namespace rsim::policies::scripted
