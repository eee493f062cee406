#pragma once

// A cartesian action group's controller (manifest::CartesianController): it turns an end-effector
// command (a delta from the measured pose, or an absolute pose) into joint targets for the
// position servos of a joint_position group. rsim's arms have position servos only, so this is
// differential IK rather than an operational-space controller: each control step it reads the
// measured joints, iterates damped least squares on the site's Jacobian towards the commanded
// pose with a null-space pull to a posture, bounds each joint's step and clamps it to the
// joint's range, and writes the targets as ctrl.
//
// The controller works in a scratch mjData: it copies the state's qpos there and never writes the
// state except the driven actuators' ctrl. Worker threads share one controller (a session's
// ActionMap serves every worker), so each call leases a scratch from a small pool: calls are
// thread-safe and a call's result depends only on its arguments. A scratch is allocated only
// when more calls run at once than ever before.
//
// A mocap_weld controller (Meta-World's Sawyer) instead moves a mocap body welded to the hand:
// mocap_pos += clip(command) * scale, in float32 where the group says so, and sets mocap_quat.
//
// Failure modes: the constructor throws rsim::Error naming the group when the site, the base
// body, the mocap body (or a body that is not mocap), a driven joint or a driven actuator is
// missing from the model, or a driven DoF is not a hinge or slide (the checker reports these
// first). Apply never throws: an unreachable command ends at the joint limits or the step bound.

#include <array>
#include <cstdint>
#include <memory>
#include <mutex>
#include <span>
#include <string>
#include <vector>

#include <mujoco/mujoco.h>
#include <Eigen/Core>

#include "manifest/compatibility.h"
#include "manifest/robot_description.h"
#include "sim/mujoco_ptr.h"

namespace rsim::sim {

class CartesianController {
 public:
  CartesianController(const mjModel& model, const manifest::RobotDescription& robot,
                      const manifest::ActionGroup& group, const manifest::SceneSurface& surface);
  // A copy shares nothing with the original (its own scratch pool).
  CartesianController(const CartesianController& other);
  CartesianController& operator=(const CartesianController&) = delete;

  std::size_t dim() const { return static_cast<std::size_t>(dim_); }
  bool is_delta() const { return delta_; }
  bool is_mocap() const { return mocap_ >= 0; }
  int site_id() const { return site_; }
  const manifest::CartesianController& spec() const { return spec_; }
  // The driven joints' qpos and dof addresses, in the driven group's order.
  const std::vector<int>& qpos_addresses() const { return qpos_; }
  const std::vector<int>& dof_addresses() const { return dofs_; }

  // Writes the driven actuators' ctrl for `command` (dim() values, action units). Returns how
  // many values were clipped (action_clip) or clamped (a joint range, a ctrlrange).
  int Apply(std::span<const double> command, mjData& data) const;

  // The site's measured pose in the controller's frame: position (m), then the rotation in the
  // group's form (axis-angle for delta groups, "ee" frame reported as base-free world pose).
  void ReadPose(const mjData& data, std::span<double> pose) const;

  // The command that takes the site from its measured pose to `pos` / `quat` (world, MuJoCo's
  // w x y z), in action units and clipped as Apply would clip it. Experts act through it.
  void CommandFor(const mjData& data, const std::array<double, 3>& pos,
                  const std::array<double, 4>& quat, std::span<double> command) const;

 private:
  // One call's working memory.
  struct Scratch {
    DataPtr data;
    std::vector<mjtNum> jacp, jacr;  // 3 x nv each
    Eigen::Matrix<double, 6, Eigen::Dynamic> jacobian, solved;
    Eigen::VectorXd q, q0, step, pull;
  };
  // A scratch from the pool for the duration of one call.
  class Lease {
   public:
    explicit Lease(const CartesianController& owner);
    ~Lease();
    Lease(const Lease&) = delete;
    Lease& operator=(const Lease&) = delete;
    Scratch& operator*() const { return *scratch_; }

   private:
    const CartesianController& owner_;
    std::unique_ptr<Scratch> scratch_;
  };

  std::unique_ptr<Scratch> MakeScratch() const;
  // mocap_weld: Meta-World's set_xyz_action onto the mocap body. Returns 0 (Apply counts clips).
  int ApplyMocap(std::span<const double> command, mjData& data) const;
  // Scratch kinematics at `qpos` (nq values).
  void Load(Scratch& s, const mjtNum* qpos) const;
  // The frame's rotation (world from frame, row-major) and origin in the scratch state.
  void Frame(const Scratch& s, mjtNum rotation[9], mjtNum origin[3]) const;

  const mjModel& model_;
  manifest::CartesianController spec_;
  bool delta_ = true;
  int dim_ = 0;
  int rotation_dim_ = 0;
  int site_ = -1;
  int frame_body_ = -1;   // -1: world or ee
  int mocap_ = -1;        // mocap_weld: the mocap index (model.body_mocapid)
  bool float32_ = false;  // the group's arithmetic is float32
  std::array<double, 4> mocap_quat_{1, 0, 0, 0};
  std::vector<int> qpos_, dofs_, actuators_;
  std::vector<double> lo_, hi_, kp_, posture_;
  std::vector<bool> limited_;
  std::vector<double> ctrl_lo_, ctrl_hi_;
  std::vector<bool> ctrl_limited_;

  mutable std::mutex pool_mutex_;
  mutable std::vector<std::unique_ptr<Scratch>> pool_;  // idle scratches
};

}  // namespace rsim::sim
