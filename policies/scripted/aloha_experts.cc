#include "policies/scripted/aloha_experts.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <optional>
#include <string>
#include <vector>

#include "manifest/error.h"
#include "policies/scripted/ik.h"

namespace rsim::policies::scripted {
namespace {

using Vec3 = std::array<double, 3>;
using Quat = std::array<double, 4>;

// Normalised gripper action: 1 fully open, 0 closed (squeezing whatever is between the pads).
constexpr double kOpen = 1.0;
constexpr double kClosed = 0.0;
// The first reach is solved once per episode from far seeds: allow the solver more iterations.
constexpr int kFirstReachIterations = 300;

Vec3 operator+(const Vec3& a, const Vec3& b) { return {a[0] + b[0], a[1] + b[1], a[2] + b[2]}; }
Vec3 operator-(const Vec3& a, const Vec3& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
Vec3 operator*(double s, const Vec3& a) { return {s * a[0], s * a[1], s * a[2]}; }
double Dot(const Vec3& a, const Vec3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
double Norm(const Vec3& a) { return std::sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]); }
Vec3 Cross(const Vec3& a, const Vec3& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}

// The orientation whose x and y axes are `x` and `y` (orthonormal) in world coordinates.
Quat QuatFromAxes(const Vec3& x, const Vec3& y) {
  const Vec3 z = Cross(x, y);
  const double mat[9] = {x[0], y[0], z[0], x[1], y[1], z[1], x[2], y[2], z[2]};
  Quat q;
  mju_mat2Quat(q.data(), mat);
  return q;
}

// Shortest-arc interpolation from a (t = 0) to b (t = 1).
Quat Slerp(const Quat& a, const Quat& b, double t) {
  double velocity[3];
  mju_subQuat(velocity, b.data(), a.data());  // a * exp(velocity) = b
  Quat q = a;
  mju_quatIntegrate(q.data(), velocity, t);
  return q;
}

// One arm's end-effector target: gripper site pose and normalised opening.
struct EePose {
  Vec3 pos{};
  Quat quat{1, 0, 0, 0};
  double gripper = 0;
};

// Timed waypoints (seconds since the episode's first action), interpolated linearly in
// position and opening and by slerp in orientation; held before the first and after the last.
class Trajectory {
 public:
  void Start(const EePose& pose) { points_.assign(1, {0.0, pose}); }

  // Appends a waypoint at `time` (>= the last one's); unset fields keep the previous waypoint's
  // values. Returns its index, for closed-loop edits.
  std::size_t To(double time, std::optional<Vec3> pos = {}, std::optional<Quat> quat = {},
                 std::optional<double> gripper = {}) {
    Point point = points_.back();
    point.time = std::max(time, point.time);
    if (pos) point.pose.pos = *pos;
    if (quat) point.pose.quat = *quat;
    if (gripper) point.pose.gripper = *gripper;
    points_.push_back(point);
    return points_.size() - 1;
  }

  std::size_t size() const { return points_.size(); }
  EePose& pose(std::size_t i) { return points_[i].pose; }
  double time(std::size_t i) const { return points_[i].time; }

  EePose At(double time) const {
    if (time <= points_.front().time) return points_.front().pose;
    for (std::size_t i = 1; i < points_.size(); ++i) {
      const Point& b = points_[i];
      if (time > b.time) continue;
      const Point& a = points_[i - 1];
      const double span = b.time - a.time;
      const double s = span > 0 ? (time - a.time) / span : 1.0;
      EePose pose;
      pose.pos = a.pose.pos + s * (b.pose.pos - a.pose.pos);
      pose.quat = Slerp(a.pose.quat, b.pose.quat, s);
      pose.gripper = a.pose.gripper + s * (b.pose.gripper - a.pose.gripper);
      return pose;
    }
    return points_.back().pose;
  }

 private:
  struct Point {
    double time = 0;
    EePose pose;
  };
  std::vector<Point> points_;
};

struct Arm {
  std::string side;  // "left" / "right"
  int site = -1;
  std::vector<std::size_t> action_index;  // action row index of each IK joint
  std::vector<int> qpos;                  // and its qpos address
  std::size_t gripper_index = 0;
  int gripper_qpos = -1;
  std::unique_ptr<SiteIk> ik;
  std::vector<double> q;  // IK solution, warm start of the next solve
  Trajectory trajectory;
  std::optional<Vec3> pos_override;  // closed-loop position target replacing the trajectory's
  IkTarget target;
  int wrist_angle = -1;  // index in q of the wrist pitch joint, if the arm has one
  // The first reach runs in joint space, from the start pose to an IK solution of the first
  // waypoint: out of ALOHA's start pose (wrist pitch near 0, the forearm and wrist rolls nearly
  // aligned), step-by-step IK tends to take the flipped-wrist branch (both rolls near +-pi).
  double joint_move_end = 0;
  std::vector<double> joint_move_from, joint_move_to;
};

class AlohaExpert : public Policy {
 public:
  AlohaExpert(const PolicyContext& context, std::string name)
      : model_(context.model),
        actions_(context.actions),
        name_(std::move(name)),
        control_hz_(context.task.control_hz > 0 ? context.task.control_hz : 50.0) {
    arms_[kLeft] = MakeArm("left");
    arms_[kRight] = MakeArm("right");
  }

  void Reset(std::uint64_t /*seed*/) override {
    planned_ = false;
    for (Arm& arm : arms_) arm.pos_override.reset();
  }

  void Act(const Observation& observation, ActionChunk& chunk) override {
    if (observation.privileged == nullptr) {
      throw Error(name_ + ": needs the simulator state (Observation::privileged); scripted " +
                  "experts run only inside rsim's own rollouts");
    }
    const mjData& data = *observation.privileged;
    if (!planned_) {
      for (Arm& arm : arms_) {
        for (std::size_t j = 0; j < arm.q.size(); ++j) arm.q[j] = data.qpos[arm.qpos[j]];
        arm.trajectory.Start(Current(arm, data));
      }
      Plan(data);
      for (Arm& arm : arms_) PlanFirstReach(arm, data);
      planned_ = true;
      start_step_ = observation.step;
    }
    // Aim at where the arm should be at the end of this control step.
    const double time = (observation.step - start_step_ + 1) / control_hz_;
    Correct(time, data);

    const int dim = static_cast<int>(actions_.dim());
    chunk.Resize(1, dim);
    std::span<double> row = chunk.Row(0);
    for (std::size_t i = 0; i < row.size(); ++i) {
      row[i] = i < observation.state.size() ? observation.state[i] : 0.0;
    }
    for (Arm& arm : arms_) {
      const EePose pose = arm.trajectory.At(time);
      if (time < arm.joint_move_end) {
        const double s = time / arm.joint_move_end;
        for (std::size_t j = 0; j < arm.q.size(); ++j) {
          const double q =
              arm.joint_move_from[j] + s * (arm.joint_move_to[j] - arm.joint_move_from[j]);
          row[arm.action_index[j]] = actions_.ToAction(arm.action_index[j], q);
        }
        row[arm.gripper_index] = std::clamp(pose.gripper, kClosed, kOpen);
        continue;
      }
      if (arm.joint_move_end > 0 && !arm.joint_move_to.empty()) {
        arm.q = arm.joint_move_to;  // warm start on the chosen branch
        arm.joint_move_to.clear();
      }
      arm.target.pos = arm.pos_override ? *arm.pos_override : pose.pos;
      arm.target.quat = pose.quat;
      arm.target.use_orientation = true;
      arm.ik->Solve(data, arm.target, arm.q);
      for (std::size_t j = 0; j < arm.q.size(); ++j) {
        row[arm.action_index[j]] = actions_.ToAction(arm.action_index[j], arm.q[j]);
      }
      row[arm.gripper_index] = std::clamp(pose.gripper, kClosed, kOpen);
    }
  }

 protected:
  enum Side { kLeft = 0, kRight = 1 };

  // Lays out both arms' waypoints; each trajectory already starts at the arm's current pose.
  virtual void Plan(const mjData& data) = 0;
  // Closed-loop corrections before the step's targets are read; `time` in seconds.
  virtual void Correct(double /*time*/, const mjData& /*data*/) {}

  Arm& arm(Side side) { return arms_[side]; }

  int RequireBody(const char* body) const {
    const int id = mj_name2id(&model_, mjOBJ_BODY, body);
    if (id < 0) throw Error(name_ + ": the scene has no body '" + body + "'");
    return id;
  }

  static Vec3 BodyPos(const mjData& data, int body) {
    return {data.xpos[3 * body], data.xpos[3 * body + 1], data.xpos[3 * body + 2]};
  }
  static Vec3 BodyAxisX(const mjData& data, int body) {
    const double* m = data.xmat + 9 * body;
    return {m[0], m[3], m[6]};
  }
  static Vec3 SitePos(const mjData& data, int site) {
    return {data.site_xpos[3 * site], data.site_xpos[3 * site + 1], data.site_xpos[3 * site + 2]};
  }

  double control_hz() const { return control_hz_; }

 private:
  Arm MakeArm(const std::string& side) {
    Arm arm;
    arm.side = side;
    const std::string site = side + "/gripper_site";
    arm.site = mj_name2id(&model_, mjOBJ_SITE, site.c_str());
    if (arm.site < 0) throw Error(name_ + ": the scene has no site '" + site + "'");
    bool gripper = false;
    std::vector<int> dofs;
    const std::string prefix = side + "/";
    for (std::size_t i = 0; i < actions_.dofs().size(); ++i) {
      const sim::DofMap& dof = actions_.dofs()[i];
      if (dof.joint.rfind(prefix, 0) != 0) continue;
      if (dof.is_gripper) {
        arm.gripper_index = i;
        arm.gripper_qpos = dof.qpos_address;
        gripper = true;
      } else {
        if (dof.joint == side + "/wrist_angle") arm.wrist_angle = static_cast<int>(arm.q.size());
        arm.action_index.push_back(i);
        arm.q.push_back(0.0);
        arm.qpos.push_back(dof.qpos_address);
        dofs.push_back(dof.dof_address);
      }
    }
    if (dofs.empty() || !gripper) {
      throw Error(name_ + ": the action map has no " + side + " arm and gripper DoFs (joints '" +
                  prefix + "...'); this expert needs ALOHA's 14-D action");
    }
    arm.ik = std::make_unique<SiteIk>(model_, arm.site, dofs);
    return arm;
  }

  // Solves the first waypoint from the start pose, and from it with the wrist pitch at +-1 rad,
  // and keeps the converged solution nearest the start pose in joint space. If none converges
  // the arm reaches in Cartesian space like the later segments.
  void PlanFirstReach(Arm& arm, const mjData& data) {
    arm.joint_move_end = 0;
    arm.joint_move_from = arm.q;
    arm.joint_move_to.clear();
    if (arm.trajectory.size() < 2 || arm.trajectory.time(1) <= 0) return;
    const EePose& goal = arm.trajectory.pose(1);
    IkTarget target{goal.pos, goal.quat, true};
    std::vector<std::vector<double>> seeds = {arm.q};
    if (arm.wrist_angle >= 0) {
      for (double pitch : {1.0, -1.0}) {
        seeds.push_back(arm.q);
        seeds.back()[static_cast<std::size_t>(arm.wrist_angle)] = pitch;
      }
    }
    double best = 0;
    for (std::vector<double>& q : seeds) {
      const IkResult result = arm.ik->Solve(data, target, q, kFirstReachIterations);
      if (!result.converged) continue;
      double distance = 0;
      for (std::size_t j = 0; j < q.size(); ++j) distance += std::abs(q[j] - arm.q[j]);
      if (arm.joint_move_to.empty() || distance < best) {
        best = distance;
        arm.joint_move_to = q;
      }
    }
    if (!arm.joint_move_to.empty()) arm.joint_move_end = arm.trajectory.time(1);
  }

  EePose Current(const Arm& arm, const mjData& data) const {
    EePose pose;
    pose.pos = SitePos(data, arm.site);
    mju_mat2Quat(pose.quat.data(), data.site_xmat + 9 * arm.site);
    const sim::DofMap& dof = actions_.dofs()[arm.gripper_index];
    pose.gripper = (data.qpos[arm.gripper_qpos] - dof.offset) / dof.scale;
    return pose;
  }

  const mjModel& model_;
  const sim::ActionMap& actions_;
  std::string name_;
  double control_hz_;
  std::array<Arm, 2> arms_;
  bool planned_ = false;
  int start_step_ = 0;
};

// ---- transfer_cube ------------------------------------------------------------------------

class TransferCubeExpert : public AlohaExpert {
 public:
  explicit TransferCubeExpert(const PolicyContext& context)
      : AlohaExpert(context, "scripted_transfer_cube"), cube_(RequireBody("cube")) {}

 private:
  static constexpr Vec3 kMeet = {0.0, 0.5, 0.25};  // hand-over point
  // Right gripper pitch below the horizontal. ACT tilts it 60 deg; on this arm 60 deg puts the
  // wrist pitch joint near 0 at the grasp (forearm and wrist rolls aligned), where the IK
  // winds the two rolls up to +-1.4 rad in opposite directions. At 75 deg they stay under 0.2.
  static constexpr double kRightTilt = 75.0 * std::numbers::pi / 180.0;
  static constexpr Vec3 kLeftGraspOffset = {-0.005, 0, 0};  // left site vs the cube centre

  void Plan(const mjData& data) override {
    const Vec3 cube = BodyPos(data, cube_);
    const double c = std::cos(kRightTilt), s = std::sin(kRightTilt);
    // Right: pointing kRightTilt below the horizontal towards -x, fingers closing along y.
    const Quat right_grasp = QuatFromAxes({-c, 0, -s}, {0, -1, 0});
    // Left: pointing +x at the hand-over, fingers closing along z (vertical).
    const Quat left_grasp = QuatFromAxes({1, 0, 0}, {0, 0, 1});
    Trajectory& right = arm(kRight).trajectory;
    Trajectory& left = arm(kLeft).trajectory;

    double t = 1.0;  // above the cube; the left arm waits beside the hand-over point
    right.To(t, cube + Vec3{0, 0, 0.08}, right_grasp, kOpen);
    left.To(t + 0.5, kMeet + Vec3{-0.12, 0, 0}, left_grasp, kOpen);
    t += 0.7;  // down to the cube
    right.To(t, cube);
    t += 0.5;  // close
    right.To(t, {}, {}, kClosed);
    t += 0.2;
    right.To(t);
    t += 0.8;  // lift
    right.To(t, cube + Vec3{0, 0, 0.10});
    t += 1.2;  // carry to the hand-over point
    right.To(t, kMeet + Vec3{0.02, 0, 0});
    left.To(t);
    approach_start_ = t;
    t += 0.8;  // left closes in on the cube (target re-read every step)
    left_grasp_.clear();
    left_grasp_.push_back(left.To(t, kMeet + kLeftGraspOffset));
    right.To(t);
    close_start_ = t;
    t += 0.5;  // left closes
    left_grasp_.push_back(left.To(t, {}, {}, kClosed));
    right.To(t);
    t += 0.2;
    left_grasp_.push_back(left.To(t));
    right.To(t);
    t += 0.4;  // right lets go and backs off
    right.To(t, {}, {}, kOpen);
    t += 0.6;
    right.To(t, kMeet + Vec3{0.12, 0, 0.03});
  }

  void Correct(double time, const mjData& data) override {
    if (time < approach_start_ || time >= close_start_) return;
    const Vec3 goal = BodyPos(data, cube_) + kLeftGraspOffset;
    for (std::size_t i : left_grasp_) arm(kLeft).trajectory.pose(i).pos = goal;
  }

  int cube_;
  double approach_start_ = 0, close_start_ = 0;
  std::vector<std::size_t> left_grasp_;
};

// ---- insertion ----------------------------------------------------------------------------

class InsertionExpert : public AlohaExpert {
 public:
  explicit InsertionExpert(const PolicyContext& context)
      : AlohaExpert(context, "scripted_insertion"),
        peg_(RequireBody("peg")),
        socket_(RequireBody("socket")) {}

 private:
  static constexpr Vec3 kMeet = {0.0, 0.5, 0.15};
  static constexpr Vec3 kPegGrasp = {0.03, 0, 0.008};  // right site vs the peg centre
  static constexpr Vec3 kSocketGrasp = {0, 0, 0.003};  // left site vs the socket centre
  // Peg centre on the socket axis at (kAxisOffset - depth) from the socket centre: 0.04 to the
  // mouth plus 0.06 half-length, so depth 0 puts the peg's tip at the mouth; the pin is 5 cm in.
  static constexpr double kAxisOffset = 0.10;
  static constexpr double kAlignDepth = -0.02;
  static constexpr double kFinalDepth = 0.055;  // 5 mm past the pin's tip: presses on it
  static constexpr double kLateralGain = 0.1;   // per control step
  static constexpr double kMaxBias = 0.01;      // m
  static constexpr double kMaxSpeed = 0.15;     // m/s of the corrected target

  void Plan(const mjData& data) override {
    const Vec3 peg = BodyPos(data, peg_);
    const Vec3 socket = BodyPos(data, socket_);
    const Quat right_down = QuatFromAxes({0, 0, -1}, {0, -1, 0});
    const Quat left_down = QuatFromAxes({0, 0, -1}, {0, 1, 0});
    Trajectory& right = arm(kRight).trajectory;
    Trajectory& left = arm(kLeft).trajectory;
    const Vec3 peg_grasp = peg + kPegGrasp;
    const Vec3 socket_grasp = socket + kSocketGrasp;
    const Vec3 above = {0, 0, 0.08};

    double t = 1.0;  // above the objects
    right.To(t, peg_grasp + above, right_down, kOpen);
    left.To(t, socket_grasp + above, left_down, kOpen);
    t += 0.6;  // down
    right.To(t, peg_grasp);
    left.To(t, socket_grasp);
    t += 0.4;  // close
    right.To(t, {}, {}, kClosed);
    left.To(t, {}, {}, kClosed);
    t += 0.1;
    right.To(t);
    left.To(t);
    t += 0.8;  // lift
    right.To(t, peg_grasp + Vec3{0, 0, 0.10});
    left.To(t, socket_grasp + Vec3{0, 0, 0.10});
    t += 1.1;  // meet: socket mouth towards the peg, 2 cm of air between them
    right.To(t, kMeet + Vec3{0.14, 0, 0});
    left.To(t, kMeet + Vec3{-0.06, 0, 0});
    t += 0.2;
    right.To(t);
    left.To(t);
    align_start_ = t;
    insert_start_ = t + 0.6;
    insert_end_ = insert_start_ + 1.4;
  }

  // From align_start_ on, the right site target comes from the measured poses: the peg centre's
  // goal on the socket axis, minus the peg's offset from the site (measured in the gripper frame
  // until the insertion starts, then frozen, so a peg held back by the pin does not drag the
  // target along with a slipping hand), plus an integral of the error across the axis only. The
  // target moves at a bounded speed; along the axis it presses at most kFinalDepth past the pin.
  void Correct(double time, const mjData& data) override {
    if (time < align_start_) return;
    Arm& right = arm(kRight);
    if (!right.pos_override) {
      right.pos_override = right.trajectory.At(time).pos;
      lateral_bias_ = {0, 0, 0};
    }
    const Vec3 site = SitePos(data, right.site);
    const double* r = data.site_xmat + 9 * right.site;
    const Vec3 peg = BodyPos(data, peg_);
    if (time < insert_start_) {  // peg offset in the gripper frame: R^T (peg - site)
      const Vec3 d = peg - site;
      for (int i = 0; i < 3; ++i) peg_in_hand_[i] = r[i] * d[0] + r[3 + i] * d[1] + r[6 + i] * d[2];
    }
    Vec3 offset;
    for (int i = 0; i < 3; ++i) {
      offset[i] = r[3 * i] * peg_in_hand_[0] + r[3 * i + 1] * peg_in_hand_[1] +
                  r[3 * i + 2] * peg_in_hand_[2];
    }
    const double s = std::clamp((time - insert_start_) / (insert_end_ - insert_start_), 0.0, 1.0);
    const double depth = kAlignDepth + s * (kFinalDepth - kAlignDepth);
    const Vec3 axis = BodyAxisX(data, socket_);
    const Vec3 goal = BodyPos(data, socket_) + (kAxisOffset - depth) * axis;
    const Vec3 error = goal - peg;
    lateral_bias_ = lateral_bias_ + kLateralGain * (error - Dot(error, axis) * axis);
    if (const double n = Norm(lateral_bias_); n > kMaxBias) {
      lateral_bias_ = (kMaxBias / n) * lateral_bias_;
    }
    const Vec3 desired = goal - offset + lateral_bias_;
    Vec3 step = desired - *right.pos_override;
    const double limit = kMaxSpeed / control_hz();
    if (const double n = Norm(step); n > limit) step = (limit / n) * step;
    *right.pos_override = *right.pos_override + step;
  }

  Vec3 lateral_bias_{};
  Vec3 peg_in_hand_{};
  int peg_, socket_;
  double align_start_ = 0, insert_start_ = 0, insert_end_ = 0;
};

}  // namespace

std::unique_ptr<Policy> CreateTransferCubeExpert(const PolicyContext& context) {
  return std::make_unique<TransferCubeExpert>(context);
}

std::unique_ptr<Policy> CreateInsertionExpert(const PolicyContext& context) {
  return std::make_unique<InsertionExpert>(context);
}

}  // namespace rsim::policies::scripted
