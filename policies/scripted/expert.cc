#include "policies/scripted/expert.h"

#include <algorithm>
#include <array>

#include "core/error.h"

namespace rsim::policies::scripted {

void ExpertArm::LoadJoints(const mjData& data) {
  for (std::size_t j = 0; j < q.size(); ++j) q[j] = data.qpos[qpos[j]];
}

IkResult ExpertArm::Solve(const mjData& data, const IkTarget& target, int max_iterations) {
  return ik->Solve(data, target, q, max_iterations);
}

ScriptedExpert::ScriptedExpert(const PolicyContext& context, std::string name)
    : model_(context.model),
      actions_(context.actions),
      name_(std::move(name)),
      control_hz_(context.task.control_hz) {}

const mjData& ScriptedExpert::Privileged(const Observation& observation) const {
  if (observation.privileged == nullptr) {
    throw Error(name_ +
                ": needs the simulator state (Observation::privileged); scripted experts run "
                "only inside rsim's own rollouts");
  }
  return *observation.privileged;
}

int ScriptedExpert::Require(mjtObj type, const std::string& what) const {
  const int id = mj_name2id(&model_, type, what.c_str());
  if (id < 0) {
    throw Error(name_ + ": the scene has no " + mju_type2Str(type) + " '" + what + "'");
  }
  return id;
}

int ScriptedExpert::RequireMocap(const std::string& body) const {
  const int mocap = model_.body_mocapid[Require(mjOBJ_BODY, body)];
  if (mocap < 0) throw Error(name_ + ": the scene's body '" + body + "' is not a mocap body");
  return mocap;
}

std::size_t ScriptedExpert::DofOf(const std::string& joint, const std::string& needs) const {
  for (std::size_t i = 0; i < actions_.dofs().size(); ++i) {
    if (actions_.dofs()[i].joint == joint) return i;
  }
  throw Error(name_ + ": the action map has no DoF for joint '" + joint + "'; this expert needs " +
              needs);
}

ExpertArm ScriptedExpert::BindArm(const std::string& site, const ArmJoints& joints,
                                  const std::string& needs) const {
  ExpertArm arm;
  arm.site = Require(mjOBJ_SITE, site);
  const auto& dofs = actions_.dofs();
  auto add = [&](std::size_t i) {
    arm.action_index.push_back(i);
    arm.qpos.push_back(dofs[i].qpos_address);
    arm.dofs.push_back(dofs[i].dof_address);
  };
  std::size_t grippers = 0;
  // A skill that binds a cartesian group moves this arm through it (the group's site must be
  // the expert's); the gripper stays a DoF of its own.
  const sim::CartesianSegment* cartesian = nullptr;
  for (const sim::CartesianSegment& segment : actions_.cartesian()) {
    if (segment.controller.site_id() == arm.site) cartesian = &segment;
  }
  if (cartesian == nullptr && !actions_.cartesian().empty()) {
    throw Error(name_ + ": the bound cartesian group commands site '" +
                actions_.cartesian().front().controller.spec().site +
                "'; this expert moves site '" + site + "' and needs " + needs);
  }
  if (cartesian != nullptr) {
    if (cartesian->controller.spec().rotation == "none") {
      throw Error(name_ +
                  ": the bound cartesian group commands position only; this expert "
                  "orients its hand and needs " +
                  needs);
    }
    arm.cartesian = &cartesian->controller;
    arm.cartesian_row = cartesian->offset;
    arm.qpos = cartesian->controller.qpos_addresses();
    arm.dofs = cartesian->controller.dof_addresses();
  }
  if (!joints.names.empty()) {
    if (cartesian == nullptr) {
      for (const std::string& joint : joints.names) add(DofOf(joint, needs));
    }
    if (joints.gripper) {
      arm.gripper = DofOf(joints.gripper_joint, needs);
      grippers = 1;
    }
  } else {
    for (std::size_t i = 0; i < dofs.size(); ++i) {
      if (dofs[i].cartesian >= 0 || !dofs[i].joint.starts_with(joints.prefix)) continue;
      if (!dofs[i].is_gripper) {
        if (cartesian == nullptr) add(i);
      } else if (joints.gripper) {
        arm.gripper = i;
        ++grippers;
      }
    }
  }
  const bool count_ok = joints.count == 0 ? !arm.dofs.empty() : arm.dofs.size() == joints.count;
  if (!count_ok || (joints.gripper && grippers != 1)) {
    std::string found = std::to_string(arm.dofs.size()) + " arm DoFs";
    if (!joints.prefix.empty()) found += " under '" + joints.prefix + "'";
    if (joints.gripper) found += " and " + std::to_string(grippers) + " gripper DoFs";
    throw Error(name_ + ": the action does not fit (found " + found + "); this expert needs " +
                needs);
  }
  arm.q.assign(arm.dofs.size(), 0.0);
  arm.ik = std::make_unique<SiteIk>(model_, arm.site, arm.dofs);
  return arm;
}

std::span<double> ScriptedExpert::StartRow(const Observation& observation,
                                           ActionChunk& chunk) const {
  chunk.Resize(1, static_cast<int>(actions_.dim()));
  std::span<double> row = chunk.Row(0);
  for (std::size_t i = 0; i < row.size(); ++i) {
    row[i] = i < observation.state.size() && !actions_.dofs()[i].cartesian_delta
                 ? observation.state[i]
                 : 0.0;  // a delta row holds at 0
  }
  return row;
}

void ScriptedExpert::WriteArm(const ExpertArm& arm, std::span<const double> q,
                              std::span<double> row) const {
  for (std::size_t j = 0; j < arm.action_index.size(); ++j) {
    row[arm.action_index[j]] = actions_.ToAction(arm.action_index[j], q[j]);
  }
}

void ScriptedExpert::DriveArm(ExpertArm& arm, const mjData& data, const IkTarget& target,
                              std::span<double> row) const {
  if (arm.cartesian != nullptr) {
    std::array<double, 4> quat = target.quat;
    if (!target.use_orientation) mju_mat2Quat(quat.data(), data.site_xmat + 9 * arm.site);
    arm.cartesian->CommandFor(data, target.pos, quat,
                              row.subspan(arm.cartesian_row, arm.cartesian->dim()));
    return;
  }
  arm.Solve(data, target);
  WriteArm(arm, arm.q, row);
}

double ScriptedExpert::NormalisedOpening(const mjData& data, std::size_t row) const {
  const sim::DofMap& dof = actions_.dofs()[row];
  return (data.qpos[dof.qpos_address] - dof.offset) / dof.scale;
}

EePose ScriptedExpert::SitePose(const mjData& data, int site) const {
  EePose pose;
  pose.pos = SitePos(data, site);
  mju_mat2Quat(pose.quat.data(), data.site_xmat + 9 * site);
  return pose;
}

WaypointExpert::WaypointExpert(const PolicyContext& context, std::string name,
                               const std::string& site, const ArmJoints& joints,
                               const std::string& needs)
    : ScriptedExpert(context, std::move(name)), arm_(BindArm(site, joints, needs)) {}

void WaypointExpert::Reset(std::uint64_t /*seed*/) { planned_ = false; }

void WaypointExpert::Act(const Observation& observation, ActionChunk& chunk) {
  const mjData& data = Privileged(observation);
  if (!planned_) {
    arm_.LoadJoints(data);
    plan_.Start(SitePose(data, arm_.site));
    Plan(data, plan_);
    start_step_ = observation.step;
    planned_ = true;
  }
  // Aim at where the hand should be at the end of this control step.
  const double time = (observation.step - start_step_ + 1) / control_hz();
  const EePose target = plan_.At(time);
  IkTarget ik_target;
  ik_target.pos = target.pos;
  ik_target.quat = target.quat;
  ik_target.use_orientation = true;
  const std::span<double> row = StartRow(observation, chunk);
  DriveArm(arm_, data, ik_target, row);
  row[*arm_.gripper] = GripperAction(target.gripper);
}

double WaypointExpert::GripperAction(double opening) const { return std::clamp(opening, 0.0, 1.0); }

Vec3 BodyPos(const mjData& data, int body) {
  return {data.xpos[3 * body], data.xpos[3 * body + 1], data.xpos[3 * body + 2]};
}

Vec3 SitePos(const mjData& data, int site) {
  return {data.site_xpos[3 * site], data.site_xpos[3 * site + 1], data.site_xpos[3 * site + 2]};
}

Vec3 BodyAxisX(const mjData& data, int body) {
  const double* m = data.xmat + 9 * body;
  return {m[0], m[3], m[6]};
}

}  // namespace rsim::policies::scripted
