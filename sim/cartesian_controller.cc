#include "sim/cartesian_controller.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Cholesky>

#include "core/error.h"

namespace rsim::sim {
namespace {

constexpr mjtNum kIdentity[4] = {1, 0, 0, 0};

int RotationDim(const std::string& form) {
  if (form == "none") return 0;
  if (form == "quaternion") return 4;
  if (form == "rot6d") return 6;
  return 3;  // axis_angle, rpy
}

// A rotation written in `form` (already in radians where the form has angles) as a quaternion.
void FormToQuat(const std::string& form, const double* v, mjtNum quat[4]) {
  mju_copy4(quat, kIdentity);
  if (form == "axis_angle") {
    const mjtNum angle = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    if (angle > 1e-12) {
      const mjtNum axis[3] = {v[0] / angle, v[1] / angle, v[2] / angle};
      mju_axisAngle2Quat(quat, axis, angle);
    }
  } else if (form == "rpy") {
    const mjtNum euler[3] = {v[0], v[1], v[2]};
    mju_euler2Quat(quat, euler, "XYZ");  // extrinsic x, y, z: R = Rz(yaw) Ry(pitch) Rx(roll)
  } else if (form == "quaternion") {
    mjtNum q[4] = {v[0], v[1], v[2], v[3]};
    if (mju_normalize4(q) > 1e-12) mju_copy4(quat, q);
  } else if (form == "rot6d") {
    // The first two columns, made orthonormal (Gram-Schmidt); the third is their cross product.
    mjtNum x[3] = {v[0], v[1], v[2]}, y[3] = {v[3], v[4], v[5]}, z[3];
    if (mju_normalize3(x) < 1e-12) return;
    mju_addToScl3(y, x, -mju_dot3(x, y));
    if (mju_normalize3(y) < 1e-12) return;
    mju_cross(z, x, y);
    const mjtNum mat[9] = {x[0], y[0], z[0], x[1], y[1], z[1], x[2], y[2], z[2]};
    mju_mat2Quat(quat, mat);
  }
}

void QuatToForm(const std::string& form, const mjtNum quat[4], double* out) {
  if (form == "axis_angle") {
    mjtNum vel[3];
    mju_quat2Vel(vel, quat, 1);
    std::copy(vel, vel + 3, out);
  } else if (form == "rpy") {
    mjtNum m[9];
    mju_quat2Mat(m, quat);
    out[0] = std::atan2(m[7], m[8]);
    out[1] = std::asin(std::clamp(-m[6], -1.0, 1.0));
    out[2] = std::atan2(m[3], m[0]);
  } else if (form == "quaternion") {
    const double sign = quat[0] < 0 ? -1 : 1;  // one of the two quaternions: w >= 0
    for (int i = 0; i < 4; ++i) out[i] = sign * quat[i];
  } else if (form == "rot6d") {
    mjtNum m[9];
    mju_quat2Mat(m, quat);
    const double columns[6] = {m[0], m[3], m[6], m[1], m[4], m[7]};
    std::copy(columns, columns + 6, out);
  }
}

bool Angular(const std::string& form) { return form == "axis_angle" || form == "rpy"; }

}  // namespace

CartesianController::CartesianController(const mjModel& model,
                                         const manifest::RobotDescription& robot,
                                         const manifest::ActionGroup& group,
                                         const manifest::SceneSurface& surface)
    : model_(model), spec_(*group.controller) {
  const std::string who =
      "action group " + std::to_string(group.group) + " (" + group.control_mode + ") controller";
  delta_ = group.control_mode == "cartesian_delta";
  rotation_dim_ = RotationDim(spec_.rotation);
  dim_ = 3 + rotation_dim_;
  site_ = mj_name2id(&model, mjOBJ_SITE, spec_.site.c_str());
  if (site_ < 0) throw Error(who + ": no site '" + spec_.site + "' in the compiled scene");
  if (spec_.frame == "base") {
    frame_body_ = mj_name2id(&model, mjOBJ_BODY, spec_.frame_body.value_or("").c_str());
    if (frame_body_ < 0) {
      throw Error(who + ": no base body '" + spec_.frame_body.value_or("") +
                  "' in the compiled scene");
    }
  }
  float32_ = group.arithmetic == "float32";
  if (spec_.type == "mocap_weld") {
    const int body = mj_name2id(&model, mjOBJ_BODY, spec_.mocap_body.value_or("").c_str());
    if (body < 0 || model.body_mocapid[body] < 0) {
      throw Error(who + ": '" + spec_.mocap_body.value_or("") +
                  (body < 0 ? "' is not a body" : "' is not a mocap body") + " in the scene");
    }
    mocap_ = model.body_mocapid[body];
    if (spec_.mocap_quat) {
      std::copy(spec_.mocap_quat->begin(), spec_.mocap_quat->end(), mocap_quat_.begin());
    }
    pool_.push_back(MakeScratch());
    return;
  }
  const manifest::ActionGroup* driven = robot.FindGroup(spec_.drives_group);
  if (driven == nullptr) {
    throw Error(who + ": no action group " + std::to_string(spec_.drives_group) + " to drive");
  }
  for (const manifest::ActionDof& dof : driven->dofs) {
    const manifest::JointDescription* joint = robot.FindJoint(dof.joint);
    const std::string mjcf = joint != nullptr ? joint->mjcf_name() : dof.joint;
    const int j = mj_name2id(&model, mjOBJ_JOINT, mjcf.c_str());
    if (j < 0) throw Error(who + ": no joint '" + mjcf + "' in the compiled scene");
    if (model.jnt_type[j] != mjJNT_HINGE && model.jnt_type[j] != mjJNT_SLIDE) {
      throw Error(who + ": joint '" + mjcf + "' is not a hinge or slide");
    }
    const manifest::ResolvedActuator actuator = manifest::ResolveActuator(dof.actuator, surface);
    if (actuator.index < 0)
      throw Error(who + ": " + dof.actuator.Describe() + ": " + actuator.problem);
    const int a = actuator.index;
    qpos_.push_back(model.jnt_qposadr[j]);
    dofs_.push_back(model.jnt_dofadr[j]);
    actuators_.push_back(a);
    limited_.push_back(model.jnt_limited[j] != 0);
    lo_.push_back(model.jnt_range[2 * j]);
    hi_.push_back(model.jnt_range[2 * j + 1]);
    kp_.push_back(model.actuator_gainprm[a * mjNGAIN]);
    ctrl_limited_.push_back(model.actuator_ctrllimited[a] != 0);
    ctrl_lo_.push_back(model.actuator_ctrlrange[2 * a]);
    ctrl_hi_.push_back(model.actuator_ctrlrange[2 * a + 1]);
    posture_.push_back(spec_.posture ? spec_.posture->at(qpos_.size() - 1)
                                     : model.qpos0[model.jnt_qposadr[j]]);
  }
  if (qpos_.empty())
    throw Error(who + ": group " + std::to_string(spec_.drives_group) + " has no joints");
  pool_.push_back(MakeScratch());
}

CartesianController::CartesianController(const CartesianController& other)
    : model_(other.model_),
      spec_(other.spec_),
      delta_(other.delta_),
      dim_(other.dim_),
      rotation_dim_(other.rotation_dim_),
      site_(other.site_),
      frame_body_(other.frame_body_),
      mocap_(other.mocap_),
      float32_(other.float32_),
      mocap_quat_(other.mocap_quat_),
      qpos_(other.qpos_),
      dofs_(other.dofs_),
      actuators_(other.actuators_),
      lo_(other.lo_),
      hi_(other.hi_),
      kp_(other.kp_),
      posture_(other.posture_),
      limited_(other.limited_),
      ctrl_lo_(other.ctrl_lo_),
      ctrl_hi_(other.ctrl_hi_),
      ctrl_limited_(other.ctrl_limited_) {
  pool_.push_back(MakeScratch());
}

std::unique_ptr<CartesianController::Scratch> CartesianController::MakeScratch() const {
  auto s = std::make_unique<Scratch>();
  const auto n = static_cast<Eigen::Index>(qpos_.size());
  s->data.reset(mj_makeData(&model_));
  s->jacp.assign(3 * static_cast<std::size_t>(model_.nv), 0);
  s->jacr.assign(3 * static_cast<std::size_t>(model_.nv), 0);
  s->jacobian.setZero(6, n);
  s->solved.setZero(6, n);
  s->q.setZero(n);
  s->q0.setZero(n);
  s->step.setZero(n);
  s->pull.setZero(n);
  return s;
}

CartesianController::Lease::Lease(const CartesianController& owner) : owner_(owner) {
  {
    const std::lock_guard<std::mutex> lock(owner_.pool_mutex_);
    if (!owner_.pool_.empty()) {
      scratch_ = std::move(owner_.pool_.back());
      owner_.pool_.pop_back();
    }
  }
  if (!scratch_) scratch_ = owner_.MakeScratch();
}

CartesianController::Lease::~Lease() {
  const std::lock_guard<std::mutex> lock(owner_.pool_mutex_);
  owner_.pool_.push_back(std::move(scratch_));
}

void CartesianController::Load(Scratch& scratch, const mjtNum* qpos) const {
  mju_copy(scratch.data->qpos, qpos, model_.nq);
  mj_kinematics(&model_, scratch.data.get());
  mj_comPos(&model_, scratch.data.get());
}

void CartesianController::Frame(const Scratch& scratch, mjtNum rotation[9],
                                mjtNum origin[3]) const {
  const mjData& s = *scratch.data;
  if (frame_body_ >= 0) {
    mju_copy(rotation, s.xmat + 9 * frame_body_, 9);
    mju_copy3(origin, s.xpos + 3 * frame_body_);
  } else if (spec_.frame == "ee") {
    mju_copy(rotation, s.site_xmat + 9 * site_, 9);
    mju_copy3(origin, s.site_xpos + 3 * site_);
  } else {
    const mjtNum eye[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
    mju_copy(rotation, eye, 9);
    mju_zero3(origin);
  }
}

int CartesianController::ApplyMocap(std::span<const double> command, mjData& data) const {
  // Meta-World's set_xyz_action: the clipped action times the scale, in float32 for a float32
  // action (NumPy 2 keeps a float32 array float32 against a Python float), onto mocap_pos.
  const double clip = spec_.action_clip.value_or(1e30);
  for (int k = 0; k < 3; ++k) {
    const double value = command[static_cast<std::size_t>(k)];
    double step = 0;
    if (float32_) {
      const float clipped = std::clamp(static_cast<float>(value), -static_cast<float>(clip),
                                       static_cast<float>(clip));
      step = static_cast<double>(clipped * static_cast<float>(spec_.position_scale));
    } else {
      step = std::clamp(value, -clip, clip) * spec_.position_scale;
    }
    data.mocap_pos[3 * mocap_ + k] += step;
  }
  for (int k = 0; k < 4; ++k)
    data.mocap_quat[4 * mocap_ + k] = mocap_quat_[static_cast<std::size_t>(k)];
  return 0;  // Apply counted the clips
}

int CartesianController::Apply(std::span<const double> command, mjData& data) const {
  int clipped = 0;
  double a[9] = {};
  for (int i = 0; i < dim_; ++i) {
    a[i] = command[static_cast<std::size_t>(i)];
    if (spec_.action_clip && std::abs(a[i]) > *spec_.action_clip) {
      a[i] = std::clamp(a[i], -*spec_.action_clip, *spec_.action_clip);
      ++clipped;
    }
  }
  if (mocap_ >= 0) return clipped + ApplyMocap(command, data);
  const Lease lease(*this);
  Scratch& scratch = *lease;
  Load(scratch, data.qpos);
  mjtNum frame[9], origin[3], frame_quat[4];
  Frame(scratch, frame, origin);
  mju_mat2Quat(frame_quat, frame);

  // The commanded site pose in the world.
  const mjData& s = *scratch.data;
  mjtNum offset[3] = {spec_.position_scale * a[0], spec_.position_scale * a[1],
                      spec_.position_scale * a[2]};
  mjtNum target_pos[3], site_quat[4], target_quat[4];
  mju_mulMatVec3(target_pos, frame, offset);
  mju_addTo3(target_pos, delta_ ? s.site_xpos + 3 * site_ : origin);
  mju_mat2Quat(site_quat, s.site_xmat + 9 * site_);
  double rotation[6] = {};
  for (int i = 0; i < rotation_dim_; ++i) {
    rotation[i] = a[3 + i] * (Angular(spec_.rotation) ? spec_.rotation_scale : 1.0);
  }
  mjtNum command_quat[4];
  FormToQuat(spec_.rotation, rotation, command_quat);
  if (delta_) {
    // A rotation expressed in the frame, applied in the world: F D F^-1, then onto the site.
    mjtNum inverse[4], tmp[4], world[4];
    mju_negQuat(inverse, frame_quat);
    mju_mulQuat(tmp, frame_quat, command_quat);
    mju_mulQuat(world, tmp, inverse);
    mju_mulQuat(target_quat, world, site_quat);
  } else {
    mju_mulQuat(target_quat, frame_quat, command_quat);
  }
  const bool orient = rotation_dim_ > 0;

  const auto n = static_cast<Eigen::Index>(qpos_.size());
  for (Eigen::Index j = 0; j < n; ++j)
    scratch.q0[j] = data.qpos[qpos_[static_cast<std::size_t>(j)]];
  scratch.q = scratch.q0;
  const double lambda2 = spec_.damping * spec_.damping;
  const double w = spec_.rotation_weight;
  for (std::int64_t it = 0; it < spec_.iterations; ++it) {
    if (it > 0) {
      for (Eigen::Index j = 0; j < n; ++j)
        scratch.data->qpos[qpos_[static_cast<std::size_t>(j)]] = scratch.q[j];
      mj_kinematics(&model_, scratch.data.get());
      mj_comPos(&model_, scratch.data.get());
    }
    Eigen::Matrix<double, 6, 1> error = Eigen::Matrix<double, 6, 1>::Zero();
    for (int k = 0; k < 3; ++k) error[k] = target_pos[k] - scratch.data->site_xpos[3 * site_ + k];
    mj_jacSite(&model_, scratch.data.get(), scratch.jacp.data(), scratch.jacr.data(), site_);
    for (Eigen::Index j = 0; j < n; ++j) {
      const int dof = dofs_[static_cast<std::size_t>(j)];
      for (int k = 0; k < 3; ++k) {
        scratch.jacobian(k, j) = scratch.jacp[static_cast<std::size_t>(k * model_.nv + dof)];
        scratch.jacobian(3 + k, j) =
            orient ? w * scratch.jacr[static_cast<std::size_t>(k * model_.nv + dof)] : 0;
      }
    }
    if (orient) {
      mjtNum now[4], local[3], world[3];
      mju_mat2Quat(now, scratch.data->site_xmat + 9 * site_);
      mju_subQuat(local, target_quat, now);  // now * quat(local) = target, in the site's frame
      mju_rotVecQuat(world, local, now);
      for (int k = 0; k < 3; ++k) error[3 + k] = w * world[k];
    }
    // dq = J^T (J J^T + lambda^2 I)^-1 e, plus the posture pull projected into J's null space:
    // z - J^T (J J^T + lambda^2 I)^-1 J z.
    Eigen::Matrix<double, 6, 6> normal = scratch.jacobian * scratch.jacobian.transpose();
    normal.diagonal().array() += lambda2;
    const Eigen::LDLT<Eigen::Matrix<double, 6, 6>> solver(normal);
    const Eigen::Matrix<double, 6, 1> y = solver.solve(error);
    scratch.step.noalias() = scratch.jacobian.transpose() * y;
    if (spec_.nullspace_gain > 0) {
      for (Eigen::Index j = 0; j < n; ++j) {
        scratch.pull[j] =
            spec_.nullspace_gain * (posture_[static_cast<std::size_t>(j)] - scratch.q[j]);
      }
      scratch.solved.noalias() = solver.solve(scratch.jacobian);
      const Eigen::Matrix<double, 6, 1> projected = scratch.solved * scratch.pull;
      scratch.step += scratch.pull;
      scratch.step.noalias() -= scratch.jacobian.transpose() * projected;
    }
    for (Eigen::Index j = 0; j < n; ++j) {
      const std::size_t i = static_cast<std::size_t>(j);
      double q = std::clamp(scratch.q[j] + scratch.step[j], scratch.q0[j] - spec_.max_joint_step,
                            scratch.q0[j] + spec_.max_joint_step);
      if (limited_[i]) q = std::clamp(q, lo_[i], hi_[i]);
      scratch.q[j] = q;
    }
  }
  for (Eigen::Index j = 0; j < n; ++j) {
    const std::size_t i = static_cast<std::size_t>(j);
    double ctrl = scratch.q[j];
    if (spec_.gravity_feedforward && kp_[i] > 0) ctrl += data.qfrc_bias[dofs_[i]] / kp_[i];
    if (ctrl_limited_[i] && (ctrl < ctrl_lo_[i] || ctrl > ctrl_hi_[i])) {
      ctrl = std::clamp(ctrl, ctrl_lo_[i], ctrl_hi_[i]);
      ++clipped;
    }
    data.ctrl[actuators_[i]] = ctrl;
  }
  return clipped;
}

void CartesianController::ReadPose(const mjData& data, std::span<double> pose) const {
  const Lease lease(*this);
  Scratch& scratch = *lease;
  Load(scratch, data.qpos);
  mjtNum frame[9], origin[3], frame_quat[4], relative[3], local[3], site_quat[4], inverse[4],
      in_frame[4];
  // A delta group in the ee frame reports the world pose (its own frame would read zero).
  if (spec_.frame == "ee") {
    const mjtNum eye[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
    mju_copy(frame, eye, 9);
    mju_zero3(origin);
  } else {
    Frame(scratch, frame, origin);
  }
  mju_mat2Quat(frame_quat, frame);
  mju_sub3(relative, scratch.data->site_xpos + 3 * site_, origin);
  mju_mulMatTVec3(local, frame, relative);
  std::copy(local, local + 3, pose.begin());
  mju_mat2Quat(site_quat, scratch.data->site_xmat + 9 * site_);
  mju_negQuat(inverse, frame_quat);
  mju_mulQuat(in_frame, inverse, site_quat);
  double rotation[6] = {};
  QuatToForm(
      delta_ ? (rotation_dim_ > 0 ? std::string("axis_angle") : spec_.rotation) : spec_.rotation,
      in_frame, rotation);
  for (int i = 0; i < rotation_dim_; ++i) pose[static_cast<std::size_t>(3 + i)] = rotation[i];
}

void CartesianController::CommandFor(const mjData& data, const std::array<double, 3>& pos,
                                     const std::array<double, 4>& quat,
                                     std::span<double> command) const {
  const Lease lease(*this);
  Scratch& scratch = *lease;
  Load(scratch, data.qpos);
  mjtNum frame[9], origin[3], frame_quat[4], inverse[4];
  Frame(scratch, frame, origin);
  mju_mat2Quat(frame_quat, frame);
  mju_negQuat(inverse, frame_quat);
  mjtNum world_offset[3], local[3];
  mju_sub3(world_offset, pos.data(), delta_ ? scratch.data->site_xpos + 3 * site_ : origin);
  mju_mulMatTVec3(local, frame, world_offset);
  for (int k = 0; k < 3; ++k)
    command[static_cast<std::size_t>(k)] = local[k] / spec_.position_scale;
  if (rotation_dim_ > 0) {
    mjtNum rotation_quat[4], site_quat[4], site_inverse[4], world[4], tmp[4];
    if (delta_) {
      // World rotation W = target * site^-1; in the frame D = F^-1 W F.
      mju_mat2Quat(site_quat, scratch.data->site_xmat + 9 * site_);
      mju_negQuat(site_inverse, site_quat);
      mju_mulQuat(world, quat.data(), site_inverse);
      mju_mulQuat(tmp, inverse, world);
      mju_mulQuat(rotation_quat, tmp, frame_quat);
    } else {
      mju_mulQuat(rotation_quat, inverse, quat.data());
    }
    double rotation[6] = {};
    QuatToForm(spec_.rotation, rotation_quat, rotation);
    for (int i = 0; i < rotation_dim_; ++i) {
      command[static_cast<std::size_t>(3 + i)] =
          rotation[i] / (Angular(spec_.rotation) ? spec_.rotation_scale : 1.0);
    }
  }
  if (spec_.action_clip) {
    for (int i = 0; i < dim_; ++i) {
      auto& v = command[static_cast<std::size_t>(i)];
      v = std::clamp(v, -*spec_.action_clip, *spec_.action_clip);
    }
  }
}

}  // namespace rsim::sim
