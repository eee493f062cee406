#include "sim/action_map.h"

#include <algorithm>

#include "core/error.h"
#include "sim/scene.h"

// Built with -ffp-contract=off (sim/CMakeLists.txt): a float32 group's product and sum round
// separately, as NumPy's do.

namespace rsim::sim {
namespace {

int Resolve(const manifest::SceneSurface& surface, const manifest::ActionGroup& group,
            const manifest::ActuatorRef& ref) {
  const manifest::ResolvedActuator resolved = manifest::ResolveActuator(ref, surface);
  if (resolved.index < 0) {
    throw Error("action group " + std::to_string(group.group) + ": " + ref.Describe() + ": " +
                resolved.problem);
  }
  return resolved.index;
}

void AddGroup(const mjModel& model, const manifest::SceneSurface& surface,
              const manifest::RobotDescription& robot, const manifest::ActionGroup& group,
              std::vector<DofMap>& dofs, std::vector<CartesianSegment>& cartesian) {
  if (group.controller) {
    CartesianSegment segment{dofs.size(), CartesianController(model, robot, group, surface)};
    static constexpr const char* kAxes[] = {"x", "y", "z"};
    for (std::size_t i = 0; i < segment.controller.dim(); ++i) {
      DofMap map;
      map.joint = group.controller->site + "." +
                  (i < 3 ? kAxes[i] : group.controller->rotation + std::to_string(i - 3));
      map.actuator = "controller of group " + std::to_string(group.group);
      map.cartesian = static_cast<int>(cartesian.size());
      map.cartesian_delta = segment.controller.is_delta();
      dofs.push_back(std::move(map));
    }
    cartesian.push_back(std::move(segment));
    return;
  }
  for (const manifest::ActionDof& dof : group.dofs) {
    DofMap map;
    map.joint = dof.joint;
    map.actuator = dof.actuator.Describe();
    map.scale = dof.scale;
    map.offset = dof.offset;
    map.float32 = group.arithmetic == "float32";
    map.is_gripper = dof.gripper_convention.has_value();
    map.actuator_id = Resolve(surface, group, dof.actuator);
    if (dof.mirrored_by) {
      map.mirror_id = Resolve(surface, group, *dof.mirrored_by);
      map.mirror_ctrl_limited = model.actuator_ctrllimited[map.mirror_id] != 0;
      map.mirror_ctrl_min = model.actuator_ctrlrange[2 * map.mirror_id];
      map.mirror_ctrl_max = model.actuator_ctrlrange[2 * map.mirror_id + 1];
    }
    const manifest::JointDescription* joint = robot.FindJoint(dof.joint);
    const std::string mjcf_joint = joint != nullptr ? joint->mjcf_name() : dof.joint;
    const int joint_id = mj_name2id(&model, mjOBJ_JOINT, mjcf_joint.c_str());
    if (joint_id < 0) {
      throw Error("action group " + std::to_string(group.group) + ": no joint '" + mjcf_joint +
                  "' in the compiled scene");
    }
    map.qpos_address = model.jnt_qposadr[joint_id];
    map.dof_address = model.jnt_dofadr[joint_id];
    map.ctrl_limited = model.actuator_ctrllimited[map.actuator_id] != 0;
    map.ctrl_min = model.actuator_ctrlrange[2 * map.actuator_id];
    map.ctrl_max = model.actuator_ctrlrange[2 * map.actuator_id + 1];
    dofs.push_back(std::move(map));
  }
}

}  // namespace

ActionMap ActionMap::Build(const mjModel& model, const manifest::RobotDescription& robot,
                           const std::vector<manifest::ActuatorBinding>& bindings) {
  ActionMap map;
  const manifest::SceneSurface surface = ExtractSurface(model, "the compiled scene");
  for (const auto& binding : bindings) {
    const manifest::ActionGroup* group = robot.FindGroup(binding.group);
    if (group == nullptr) throw Error("no action group " + std::to_string(binding.group));
    AddGroup(model, surface, robot, *group, map.dofs_, map.cartesian_);
  }
  return map;
}

ActionMap ActionMap::BuildAll(const mjModel& model, const manifest::RobotDescription& robot) {
  ActionMap map;
  const manifest::SceneSurface surface = ExtractSurface(model, "the compiled scene");
  for (const auto& group : robot.action_groups) {
    // A differential-IK group is an alternative to the joint group it drives; a mocap group
    // (Meta-World's hand) is the robot's only way to move its arm.
    const bool alternative = group.controller && group.controller->type == "differential_ik";
    if (!alternative) AddGroup(model, surface, robot, group, map.dofs_, map.cartesian_);
  }
  return map;
}

int ActionMap::Apply(std::span<const double> action, mjData& data) const {
  int clamped = 0;
  for (std::size_t i = 0; i < dofs_.size(); ++i) {
    const DofMap& dof = dofs_[i];
    if (dof.cartesian >= 0) continue;
    double ctrl = 0;
    if (dof.float32) {
      const float product = static_cast<float>(action[i]) * static_cast<float>(dof.scale);
      ctrl = product + static_cast<float>(dof.offset);  // a float32 sum, then widened
    } else {
      ctrl = dof.scale * action[i] + dof.offset;
    }
    if (dof.mirror_id >= 0) {
      double mirror = -ctrl;
      if (dof.mirror_ctrl_limited &&
          (mirror < dof.mirror_ctrl_min || mirror > dof.mirror_ctrl_max)) {
        mirror = std::clamp(mirror, dof.mirror_ctrl_min, dof.mirror_ctrl_max);
        ++clamped;
      }
      data.ctrl[dof.mirror_id] = mirror;
    }
    if (dof.ctrl_limited && (ctrl < dof.ctrl_min || ctrl > dof.ctrl_max)) {
      ctrl = std::clamp(ctrl, dof.ctrl_min, dof.ctrl_max);
      ++clamped;
    }
    data.ctrl[dof.actuator_id] = ctrl;
  }
  for (const CartesianSegment& segment : cartesian_) {
    clamped +=
        segment.controller.Apply(action.subspan(segment.offset, segment.controller.dim()), data);
  }
  return clamped;
}

void ActionMap::ReadState(const mjData& data, std::span<double> state) const {
  for (std::size_t i = 0; i < dofs_.size(); ++i) {
    if (dofs_[i].cartesian >= 0) continue;
    state[i] = (data.qpos[dofs_[i].qpos_address] - dofs_[i].offset) / dofs_[i].scale;
  }
  for (const CartesianSegment& segment : cartesian_) {
    segment.controller.ReadPose(data, state.subspan(segment.offset, segment.controller.dim()));
  }
}

}  // namespace rsim::sim
