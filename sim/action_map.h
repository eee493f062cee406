#pragma once

// The action contract between a policy and the scene: the bound action groups' DoFs in action
// order, each an affine map from action units to one actuator's ctrl (ALOHA's normalised gripper
// 0..1 -> finger travel). Built once per scene from the robot file and the compatibility
// bindings; applying an action allocates nothing.

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include <mujoco/mujoco.h>

#include "manifest/compatibility.h"
#include "manifest/robot_description.h"
#include "sim/cartesian_controller.h"

namespace rsim::sim {

struct DofMap {
  std::string joint;     // robot-file joint name
  std::string actuator;  // the robot file's reference to it, for messages
  int actuator_id = -1;
  int mirror_id = -1;  // an actuator driven with -ctrl (ActionDof::mirrored_by), or -1
  double mirror_ctrl_min = 0, mirror_ctrl_max = 0;
  bool mirror_ctrl_limited = false;
  bool float32 = false;   // the group's arithmetic is float32 (ActionGroup::arithmetic)
  int qpos_address = -1;  // the driven joint's qpos, for the state vector
  int dof_address = -1;   // its qvel
  double scale = 1.0;     // ctrl = scale * action + offset
  double offset = 0.0;
  bool ctrl_limited = false;
  double ctrl_min = 0, ctrl_max = 0;
  bool is_gripper = false;
  // Set on a cartesian group's rows: the index into ActionMap::cartesian(). Such a row drives
  // no actuator of its own (actuator_id -1); its controller writes the driven group's ctrl.
  int cartesian = -1;
  bool cartesian_delta = false;  // a delta row: "hold" is 0, not the state
};

// A bound cartesian group: its rows [offset, offset + controller.dim()) of the action.
struct CartesianSegment {
  std::size_t offset = 0;
  CartesianController controller;
};

class ActionMap {
 public:
  // Maps the bound groups (in binding order) onto `model`. Throws rsim::Error if a bound
  // actuator or joint is missing from the model (the checker rules this out first).
  static ActionMap Build(const mjModel& model, const manifest::RobotDescription& robot,
                         const std::vector<manifest::ActuatorBinding>& bindings);
  // The robot's default mode, in file order (runs without a skill, e.g. `--embodiment`): every
  // group but the differential-IK ones, which are alternatives to the joints they drive.
  static ActionMap BuildAll(const mjModel& model, const manifest::RobotDescription& robot);

  std::size_t dim() const { return dofs_.size(); }
  const std::vector<DofMap>& dofs() const { return dofs_; }
  const std::vector<CartesianSegment>& cartesian() const { return cartesian_; }

  // Writes ctrl = scale * action + offset for each DoF (in float32 for a float32 group), and
  // -ctrl on its mirror, each clamped to its ctrlrange; then each cartesian group's controller
  // writes its driven joints' targets. Returns how many values were clamped or clipped.
  // `action.size()` must equal dim().
  int Apply(std::span<const double> action, mjData& data) const;
  // The state vector: each DoF's joint position in action units, (qpos - offset) / scale; a
  // cartesian group's rows read its site's pose (CartesianController::ReadPose).
  void ReadState(const mjData& data, std::span<double> state) const;
  // Action units for a desired ctrl value of DoF `i` (experts plan in ctrl space).
  double ToAction(std::size_t i, double ctrl) const {
    return (ctrl - dofs_[i].offset) / dofs_[i].scale;
  }

 private:
  std::vector<DofMap> dofs_;
  std::vector<CartesianSegment> cartesian_;
};

}  // namespace rsim::sim
