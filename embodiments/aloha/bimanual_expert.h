#pragma once

// The base of ALOHA's scripted experts: two arms, each following timed end-effector waypoints
// (policies/scripted/trajectory.h) through IK, the first reach in joint space (out of ALOHA's
// start pose, wrist pitch near 0 with the forearm and wrist rolls nearly aligned, step-by-step
// IK tends to take the flipped-wrist branch with both rolls near +-pi), and a hook for
// closed-loop corrections each step. A task's expert lays out the waypoints (Plan) and corrects
// them (Correct).

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "policies/scripted/expert.h"

namespace rsim::embodiments::aloha {

// Normalised gripper action: kOpen fully open, kClosed closed (squeezing whatever is between the
// pads).
using policies::scripted::kClosed;
using policies::scripted::kOpen;
using policies::scripted::Quat;
using policies::scripted::Vec3;
using policies::scripted::operator+;
using policies::scripted::operator-;
using policies::scripted::operator*;

struct BimanualArm {
  policies::scripted::ExpertArm ik;
  policies::scripted::Trajectory trajectory;
  std::optional<Vec3> pos_override;  // closed-loop position target replacing the trajectory's
  policies::scripted::IkTarget target;
  int wrist_angle = -1;  // index in ik.q of the wrist pitch joint
  // The first reach: joint space, from the start pose to an IK solution of the first waypoint.
  double joint_move_end = 0;
  std::vector<double> joint_move_from, joint_move_to;
};

// Where each arm's IK aims: a site on each gripper, and how far the grasp point (between the
// finger pads) lies behind that site along the gripper's x axis. Waypoints are grasp points; rsim's
// scene puts its site there (offset 0), gym-aloha's only has sites at its fingertips.
struct GripperSites {
  std::string left, right;
  double grasp_behind_site = 0;  // metres
};
inline const GripperSites kRsimGripperSites{"left/gripper_site", "right/gripper_site", 0};

class BimanualExpert : public policies::scripted::ScriptedExpert {
 public:
  void Reset(std::uint64_t seed) override;
  void Act(const policies::Observation& observation, policies::ActionChunk& chunk) override;

 protected:
  enum Side { kLeft = 0, kRight = 1 };

  BimanualExpert(const policies::PolicyContext& context, std::string name,
                 const GripperSites& sites = kRsimGripperSites);

  // Lays out both arms' waypoints; each trajectory already starts at the arm's current pose.
  virtual void Plan(const mjData& data) = 0;
  // Closed-loop corrections before the step's targets are read; `time` in seconds.
  virtual void Correct(double /*time*/, const mjData& /*data*/) {}

  BimanualArm& arm(Side side) { return arms_[side]; }
  // Where the grasp point of the gripper carrying `site` is now (the site itself on rsim's scene).
  Vec3 GraspPos(const mjData& data, int site) const;

 private:
  BimanualArm MakeArm(const std::string& side, const std::string& site) const;
  void PlanFirstReach(BimanualArm& arm, const mjData& data);
  // The site position that puts the grasp point at `grasp` with the gripper at `quat`; with
  // sign -1, the grasp point of a site at `grasp`.
  Vec3 SiteFromGrasp(const Vec3& grasp, const Quat& quat, double sign = 1) const;

  std::array<BimanualArm, 2> arms_;
  double grasp_behind_site_ = 0;
  bool planned_ = false;
  int start_step_ = 0;
};

}  // namespace rsim::embodiments::aloha
