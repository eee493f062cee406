#include "policies/scripted/ik.h"

#include <algorithm>
#include <cmath>
#include <string>

#include <Eigen/Cholesky>

#include "core/error.h"
#include "sim/mujoco_errors.h"

namespace rsim::policies::scripted {

SiteIk::SiteIk(const mjModel& model, int site_id, std::vector<int> dof_addresses, IkOptions options)
    : model_(model), site_(site_id), dofs_(std::move(dof_addresses)), options_(options) {
  if (site_ < 0 || site_ >= model.nsite) {
    throw Error("inverse kinematics: site id " + std::to_string(site_) + " is not in the model (" +
                std::to_string(model.nsite) + " sites)");
  }
  if (dofs_.empty()) throw Error("inverse kinematics: no joints to solve over");
  for (int dof : dofs_) {
    if (dof < 0 || dof >= model.nv) {
      throw Error("inverse kinematics: DoF address " + std::to_string(dof) +
                  " is not in the model (nv " + std::to_string(model.nv) + ")");
    }
    const int joint = model.dof_jntid[dof];
    const int type = model.jnt_type[joint];
    if (type != mjJNT_HINGE && type != mjJNT_SLIDE) {
      const char* name = mj_id2name(&model, mjOBJ_JOINT, joint);
      throw Error("inverse kinematics: joint '" + std::string(name ? name : "?") +
                  "' is not a hinge or slide joint");
    }
    qpos_.push_back(model.jnt_qposadr[joint]);
    limited_.push_back(model.jnt_limited[joint] != 0);
    lo_.push_back(model.jnt_range[2 * joint]);
    hi_.push_back(model.jnt_range[2 * joint + 1]);
  }
  scratch_.reset(mj_makeData(&model));
  if (!scratch_) throw Error("inverse kinematics: could not allocate the scratch mjData");
  jacp_.resize(3 * static_cast<std::size_t>(model.nv));
  jacr_.resize(3 * static_cast<std::size_t>(model.nv));
  jacobian_.setZero(6, static_cast<Eigen::Index>(dofs_.size()));
  step_.setZero(static_cast<Eigen::Index>(dofs_.size()));
}

void SiteIk::Load(const mjData& reference, std::span<const double> q) {
  mju_copy(scratch_->qpos, reference.qpos, model_.nq);
  for (std::size_t j = 0; j < dofs_.size(); ++j) scratch_->qpos[qpos_[j]] = q[j];
}

void SiteIk::ComputeError(const IkTarget& target, Eigen::Matrix<double, 6, 1>& error,
                          double& position_error, double& rotation_error) const {
  const double* xpos = scratch_->site_xpos + 3 * site_;
  for (int i = 0; i < 3; ++i) error[i] = target.pos[i] - xpos[i];
  position_error = error.head<3>().norm();
  rotation_error = 0;
  error.tail<3>().setZero();
  if (!target.use_orientation) return;
  // Rotation taking the current frame to the target, as a world-frame rotation vector.
  double current[4], inverse[4], difference[4], velocity[3];
  mju_mat2Quat(current, scratch_->site_xmat + 9 * site_);
  mju_negQuat(inverse, current);
  mju_mulQuat(difference, target.quat.data(), inverse);
  mju_quat2Vel(velocity, difference, 1.0);
  for (int i = 0; i < 3; ++i) error[3 + i] = options_.rotation_weight * velocity[i];
  rotation_error =
      std::sqrt(velocity[0] * velocity[0] + velocity[1] * velocity[1] + velocity[2] * velocity[2]);
}

IkResult SiteIk::Solve(const mjData& reference, const IkTarget& target, std::span<double> q,
                       int max_iterations) {
  if (max_iterations < 0) max_iterations = options_.max_iterations;
  Load(reference, q);
  IkResult result;
  Eigen::Matrix<double, 6, 1> error;
  const int nv = model_.nv;
  const Eigen::Index n = static_cast<Eigen::Index>(dofs_.size());
  for (int iteration = 0;; ++iteration) {
    sim::Kinematics(model_, *scratch_);
    ComputeError(target, error, result.position_error, result.rotation_error);
    result.iterations = iteration;
    if (error.norm() < options_.tolerance) {
      result.converged = true;
      break;
    }
    if (iteration >= max_iterations) break;
    sim::RunMujoco("IK Jacobian", [&] {
      mj_comPos(&model_, scratch_.get());
      mj_jacSite(&model_, scratch_.get(), jacp_.data(), jacr_.data(), site_);
    });
    const double w = target.use_orientation ? options_.rotation_weight : 0.0;
    for (Eigen::Index j = 0; j < n; ++j) {
      const int dof = dofs_[static_cast<std::size_t>(j)];
      for (int r = 0; r < 3; ++r) {
        jacobian_(r, j) = jacp_[static_cast<std::size_t>(r * nv + dof)];
        jacobian_(3 + r, j) = w * jacr_[static_cast<std::size_t>(r * nv + dof)];
      }
    }
    Eigen::Matrix<double, 6, 6> normal;
    normal.noalias() = jacobian_ * jacobian_.transpose();
    normal.diagonal().array() += options_.damping;
    const Eigen::LDLT<Eigen::Matrix<double, 6, 6>> solver(normal);
    step_.noalias() = jacobian_.transpose() * solver.solve(error);
    for (std::size_t j = 0; j < dofs_.size(); ++j) {
      const double dq = std::clamp(step_[static_cast<Eigen::Index>(j)], -options_.max_joint_step,
                                   options_.max_joint_step);
      double value = q[j] + dq;
      if (limited_[j]) value = std::clamp(value, lo_[j], hi_[j]);
      q[j] = value;
      scratch_->qpos[qpos_[j]] = value;
    }
  }
  return result;
}

void SiteIk::Forward(const mjData& reference, std::span<const double> q, std::array<double, 3>& pos,
                     std::array<double, 4>& quat) {
  Load(reference, q);
  sim::Kinematics(model_, *scratch_);
  mju_copy3(pos.data(), scratch_->site_xpos + 3 * site_);
  mju_mat2Quat(quat.data(), scratch_->site_xmat + 9 * site_);
}

}  // namespace rsim::policies::scripted
