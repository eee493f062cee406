#pragma once

// Damped-least-squares inverse kinematics for one site over a chosen set of 1-DoF joints (one
// arm): position, and optionally orientation, of the site in world coordinates. The solver owns
// a scratch mjData; it copies the reference state's qpos into it and never writes the
// reference. After construction a solve allocates nothing.
//
// Failure modes: the constructor throws rsim::Error for a bad site id, a DoF address outside
// the model, a DoF whose joint is not a hinge or slide, or an empty DoF list. Solve never
// throws: an unreachable target ends at the iteration limit with `converged` false and the
// remaining errors reported (the joint values are then the least-squares compromise, clamped
// to the joints' ranges). The solver follows the seed's branch: near a singularity (on ALOHA,
// wrist pitch near 0 lines up the forearm and wrist rolls) a warm-started solve can wander to
// the flipped-wrist branch, so callers pick the branch with the seed. `reference` must be data
// of the solver's model.

#include <array>
#include <span>
#include <vector>

#include <mujoco/mujoco.h>
#include <Eigen/Core>

#include "sim/mujoco_ptr.h"

namespace rsim::policies::scripted {

struct IkOptions {
  int max_iterations = 60;
  double damping = 1e-4;         // lambda^2 in (J J^T + lambda^2 I)
  double rotation_weight = 0.3;  // metres per radian when position and orientation mix
  double tolerance = 1e-5;       // stop when |weighted error| falls below this
  double max_joint_step = 0.2;   // rad (or m) per iteration, per joint
};

struct IkTarget {
  std::array<double, 3> pos{};
  std::array<double, 4> quat{1, 0, 0, 0};  // site frame in world, MuJoCo (w, x, y, z)
  bool use_orientation = true;
};

struct IkResult {
  double position_error = 0;  // metres, after the last iteration
  double rotation_error = 0;  // radians (0 when orientation is not used)
  int iterations = 0;
  bool converged = false;
};

class SiteIk {
 public:
  // `dof_addresses` index qvel (mjModel::jnt_dofadr of hinge / slide joints). `model` must
  // outlive the solver.
  SiteIk(const mjModel& model, int site_id, std::vector<int> dof_addresses, IkOptions options = {});

  std::size_t size() const { return dofs_.size(); }
  int site_id() const { return site_; }

  // Solves from the seed in `q` (size()) and writes the solution there. Joints outside the
  // chosen set keep `reference`'s values. `max_iterations` < 0 uses the options' limit.
  IkResult Solve(const mjData& reference, const IkTarget& target, std::span<double> q,
                 int max_iterations = -1);

  // The site pose for joint values `q` with the rest of the state from `reference`.
  void Forward(const mjData& reference, std::span<const double> q, std::array<double, 3>& pos,
               std::array<double, 4>& quat);

 private:
  void Load(const mjData& reference, std::span<const double> q);
  // Weighted 6-D error (position; rotation_weight * rotation) of the scratch state's site.
  void ComputeError(const IkTarget& target, Eigen::Matrix<double, 6, 1>& error,
                    double& position_error, double& rotation_error) const;

  const mjModel& model_;
  int site_;
  std::vector<int> dofs_;
  std::vector<int> qpos_;
  std::vector<double> lo_, hi_;
  std::vector<bool> limited_;
  IkOptions options_;
  sim::DataPtr scratch_;
  std::vector<double> jacp_, jacr_;  // 3 x nv each
  Eigen::Matrix<double, 6, Eigen::Dynamic> jacobian_;
  Eigen::VectorXd step_;
};

}  // namespace rsim::policies::scripted
