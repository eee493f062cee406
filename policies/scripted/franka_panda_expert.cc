#include "policies/scripted/franka_panda_expert.h"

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

constexpr double kOpen = 1.0;
constexpr double kClosed = 0.0;

// One waypoint of the grasp point: time (s since the episode's first action), position,
// orientation and normalised opening.
struct Waypoint {
  double time = 0;
  Vec3 pos{};
  Quat quat{1, 0, 0, 0};
  double gripper = kOpen;
};

Waypoint Interpolate(const std::vector<Waypoint>& points, double time) {
  if (time <= points.front().time) return points.front();
  for (std::size_t i = 1; i < points.size(); ++i) {
    const Waypoint& b = points[i];
    if (time > b.time) continue;
    const Waypoint& a = points[i - 1];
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
  return points.back();
}

// Gripper pointing straight down (site z = world -z) with its fingers closing along
// (cos yaw, sin yaw, 0) (site y); yaw 0 is the home pose's orientation.
Quat DownAt(double yaw) {
  const double c = std::cos(yaw), s = std::sin(yaw);
  // Columns x = (-s, c, 0), y = (c, s, 0), z = (0, 0, -1), row-major.
  const double mat[9] = {-s, c, 0, c, s, 0, 0, 0, -1};
  Quat q;
  mju_mat2Quat(q.data(), mat);
  return q;
}

// The cube's yaw folded into [-pi/4, pi/4] (a cube looks the same every quarter turn).
double GraspYaw(const mjData& data, int body) {
  const double* m = data.xmat + 9 * body;
  double yaw = std::atan2(m[3], m[0]);
  const double quarter = std::numbers::pi / 2;
  yaw -= quarter * std::round(yaw / quarter);
  return yaw;
}

class PickPlaceExpert : public Policy {
 public:
  explicit PickPlaceExpert(const PolicyContext& context)
      : model_(context.model),
        actions_(context.actions),
        control_hz_(context.task.control_hz > 0 ? context.task.control_hz : 20.0),
        site_(Require(mjOBJ_SITE, "grip_site")),
        cube_(Require(mjOBJ_BODY, "cube")),
        basket_(Require(mjOBJ_BODY, "basket")) {
    std::vector<int> dofs;
    bool gripper = false;
    for (std::size_t i = 0; i < actions_.dofs().size(); ++i) {
      const sim::DofMap& dof = actions_.dofs()[i];
      if (dof.is_gripper) {
        gripper_index_ = i;
        gripper = true;
      } else {
        arm_index_.push_back(i);
        arm_qpos_.push_back(dof.qpos_address);
        dofs.push_back(dof.dof_address);
      }
    }
    if (dofs.size() != 7 || !gripper) {
      throw Error(
          "scripted_pick_place: needs the Panda's 7 arm DoFs and its gripper DoF in the action "
          "(found " +
          std::to_string(dofs.size()) + " arm DoFs" + (gripper ? "" : ", no gripper") +
          "); run it with both of franka_panda's action groups bound");
    }
    ik_ = std::make_unique<SiteIk>(model_, site_, dofs);
    q_.assign(dofs.size(), 0.0);
  }

  void Reset(std::uint64_t /*seed*/) override { planned_ = false; }

  void Act(const Observation& observation, ActionChunk& chunk) override {
    if (observation.privileged == nullptr) {
      throw Error(
          "scripted_pick_place: needs the simulator state (Observation::privileged); scripted "
          "experts run only inside rsim's own rollouts");
    }
    const mjData& data = *observation.privileged;
    if (!planned_) {
      for (std::size_t j = 0; j < q_.size(); ++j) q_[j] = data.qpos[arm_qpos_[j]];
      Plan(data);
      planned_ = true;
      start_step_ = observation.step;
    }
    // Aim at where the hand should be at the end of this control step.
    const double time = (observation.step - start_step_ + 1) / control_hz_;
    const Waypoint w = Interpolate(plan_, time);
    IkTarget target;
    target.pos = w.pos;
    target.quat = w.quat;
    target.use_orientation = true;
    ik_->Solve(data, target, q_);
    chunk.Resize(1, static_cast<int>(actions_.dim()));
    std::span<double> row = chunk.Row(0);
    for (std::size_t j = 0; j < q_.size(); ++j) {
      row[arm_index_[j]] = actions_.ToAction(arm_index_[j], q_[j]);
    }
    row[gripper_index_] = std::clamp(w.gripper, kClosed, kOpen);
  }

 private:
  // Grasp-point heights: the cube's centre is grasped 5 mm above its middle (deeper in the
  // pads); it is carried with its bottom 11 cm above the basket's rim and let go 4 cm above the
  // basket's floor.
  static constexpr double kGraspLift = 0.005;
  static constexpr double kApproach = 0.10;  // above the cube before descending
  static constexpr double kCarryZ = 0.22;
  static constexpr double kReleaseZ = 0.105;

  int Require(int type, const char* name) const {
    const int id = mj_name2id(&model_, type, name);
    if (id < 0) {
      throw Error(std::string("scripted_pick_place: the scene has no ") + mju_type2Str(type) +
                  " '" + name + "'");
    }
    return id;
  }

  void Plan(const mjData& data) {
    const Vec3 cube = {data.xpos[3 * cube_], data.xpos[3 * cube_ + 1], data.xpos[3 * cube_ + 2]};
    const Vec3 basket = {data.xpos[3 * basket_], data.xpos[3 * basket_ + 1],
                         data.xpos[3 * basket_ + 2]};
    const Quat grasp = DownAt(GraspYaw(data, cube_));
    const Quat place = DownAt(0.0);
    Waypoint start;
    mju_copy3(start.pos.data(), data.site_xpos + 3 * site_);
    mju_mat2Quat(start.quat.data(), data.site_xmat + 9 * site_);
    start.gripper = kOpen;
    plan_.assign(1, start);
    auto to = [&](double dt, Vec3 pos, const Quat& quat, double gripper) {
      plan_.push_back({plan_.back().time + dt, pos, quat, gripper});
    };
    const Vec3 at_cube = {cube[0], cube[1], cube[2] + kGraspLift};
    const Vec3 above_cube = {cube[0], cube[1], cube[2] + kApproach};
    const Vec3 lifted = {cube[0], cube[1], kCarryZ};
    const Vec3 over_basket = {basket[0], basket[1], basket[2] + kCarryZ};
    const Vec3 release = {basket[0], basket[1], basket[2] + kReleaseZ};
    to(1.5, above_cube, grasp, kOpen);     // above the cube
    to(1.0, at_cube, grasp, kOpen);        // down around it
    to(0.5, at_cube, grasp, kClosed);      // close
    to(0.3, at_cube, grasp, kClosed);      // squeeze
    to(1.0, lifted, grasp, kClosed);       // lift
    to(1.5, over_basket, place, kClosed);  // carry
    to(0.8, release, place, kClosed);      // lower into the basket
    to(0.5, release, place, kOpen);        // let go
    to(1.0, over_basket, place, kOpen);    // back up
  }

  const mjModel& model_;
  const sim::ActionMap& actions_;
  double control_hz_;
  int site_, cube_, basket_;
  std::vector<std::size_t> arm_index_;
  std::vector<int> arm_qpos_;
  std::size_t gripper_index_ = 0;
  std::unique_ptr<SiteIk> ik_;
  std::vector<double> q_;
  std::vector<Waypoint> plan_;
  bool planned_ = false;
  int start_step_ = 0;
};

}  // namespace

std::unique_ptr<Policy> CreateFrankaPickPlaceExpert(const PolicyContext& context) {
  return std::make_unique<PickPlaceExpert>(context);
}

}  // namespace rsim::policies::scripted
