#include "embodiments/aloha/bimanual_expert.h"

#include <algorithm>
#include <cmath>

namespace rsim::embodiments::aloha {
namespace {

// The first reach is solved once per episode from far seeds: allow the solver more iterations.
constexpr int kFirstReachIterations = 300;

}  // namespace

BimanualExpert::BimanualExpert(const policies::PolicyContext& context, std::string name,
                               const GripperSites& sites)
    : ScriptedExpert(context, std::move(name)), grasp_behind_site_(sites.grasp_behind_site) {
  arms_[kLeft] = MakeArm("left", sites.left);
  arms_[kRight] = MakeArm("right", sites.right);
}

Vec3 BimanualExpert::SiteFromGrasp(const Vec3& grasp, const Quat& quat, double sign) const {
  if (grasp_behind_site_ == 0) return grasp;  // rsim's scene: bit-identical to no offset
  const double x[3] = {1, 0, 0};
  double axis[3];
  mju_rotVecQuat(axis, x, quat.data());
  return grasp + (sign * grasp_behind_site_) * Vec3{axis[0], axis[1], axis[2]};
}

Vec3 BimanualExpert::GraspPos(const mjData& data, int site) const {
  const Vec3 pos = policies::scripted::SitePos(data, site);
  if (grasp_behind_site_ == 0) return pos;
  const double* r = data.site_xmat + 9 * site;  // the site's x axis is r's first column
  return pos - grasp_behind_site_ * Vec3{r[0], r[3], r[6]};
}

BimanualArm BimanualExpert::MakeArm(const std::string& side, const std::string& site) const {
  BimanualArm arm;
  arm.ik = BindArm(site, {.prefix = side + "/", .gripper = true},
                   "ALOHA's 14-D action (an arm and a gripper per side)");
  for (std::size_t j = 0; j < arm.ik.action_index.size(); ++j) {
    if (actions().dofs()[arm.ik.action_index[j]].joint == side + "/wrist_angle") {
      arm.wrist_angle = static_cast<int>(j);
    }
  }
  return arm;
}

void BimanualExpert::Reset(std::uint64_t /*seed*/) {
  planned_ = false;
  for (BimanualArm& arm : arms_) arm.pos_override.reset();
}

void BimanualExpert::Act(const policies::Observation& observation, policies::ActionChunk& chunk) {
  const mjData& data = Privileged(observation);
  if (!planned_) {
    for (BimanualArm& arm : arms_) {
      arm.ik.LoadJoints(data);
      policies::scripted::EePose start = SitePose(data, arm.ik.site);
      start.pos = SiteFromGrasp(start.pos, start.quat, -1);  // the grasp point
      start.gripper = NormalisedOpening(data, *arm.ik.gripper);
      arm.trajectory.Start(start);
    }
    Plan(data);
    for (BimanualArm& arm : arms_) PlanFirstReach(arm, data);
    planned_ = true;
    start_step_ = observation.step;
  }
  // Aim at where the arm should be at the end of this control step.
  const double time = (observation.step - start_step_ + 1) / control_hz();
  Correct(time, data);

  const std::span<double> row = StartRow(observation, chunk);
  for (BimanualArm& arm : arms_) {
    const policies::scripted::EePose pose = arm.trajectory.At(time);
    const double gripper = std::clamp(pose.gripper, kClosed, kOpen);
    if (time < arm.joint_move_end) {
      const double s = time / arm.joint_move_end;
      for (std::size_t j = 0; j < arm.ik.q.size(); ++j) {
        const double q =
            arm.joint_move_from[j] + s * (arm.joint_move_to[j] - arm.joint_move_from[j]);
        row[arm.ik.action_index[j]] = actions().ToAction(arm.ik.action_index[j], q);
      }
      row[*arm.ik.gripper] = gripper;
      continue;
    }
    if (arm.joint_move_end > 0 && !arm.joint_move_to.empty()) {
      arm.ik.q = arm.joint_move_to;  // warm start on the chosen branch
      arm.joint_move_to.clear();
    }
    arm.target.pos = SiteFromGrasp(arm.pos_override ? *arm.pos_override : pose.pos, pose.quat);
    arm.target.quat = pose.quat;
    arm.target.use_orientation = true;
    arm.ik.Solve(data, arm.target);
    WriteArm(arm.ik, arm.ik.q, row);
    row[*arm.ik.gripper] = gripper;
  }
}

// Solves the first waypoint from the start pose, and from it with the wrist pitch at +-1 rad,
// and keeps the converged solution nearest the start pose in joint space. If none converges
// the arm reaches in Cartesian space like the later segments.
void BimanualExpert::PlanFirstReach(BimanualArm& arm, const mjData& data) {
  arm.joint_move_end = 0;
  arm.joint_move_from = arm.ik.q;
  arm.joint_move_to.clear();
  if (arm.trajectory.size() < 2 || arm.trajectory.time(1) <= 0) return;
  const policies::scripted::EePose& goal = arm.trajectory.pose(1);
  const policies::scripted::IkTarget target{SiteFromGrasp(goal.pos, goal.quat), goal.quat, true};
  std::vector<std::vector<double>> seeds = {arm.ik.q};
  if (arm.wrist_angle >= 0) {
    for (double pitch : {1.0, -1.0}) {
      seeds.push_back(arm.ik.q);
      seeds.back()[static_cast<std::size_t>(arm.wrist_angle)] = pitch;
    }
  }
  double best = 0;
  for (std::vector<double>& q : seeds) {
    const policies::scripted::IkResult result =
        arm.ik.ik->Solve(data, target, q, kFirstReachIterations);
    if (!result.converged) continue;
    double distance = 0;
    for (std::size_t j = 0; j < q.size(); ++j) distance += std::abs(q[j] - arm.ik.q[j]);
    if (arm.joint_move_to.empty() || distance < best) {
      best = distance;
      arm.joint_move_to = q;
    }
  }
  if (!arm.joint_move_to.empty()) arm.joint_move_end = arm.trajectory.time(1);
}

}  // namespace rsim::embodiments::aloha
