#pragma once

// The skeleton every scripted expert stands on. An expert reads the simulator state (privileged
// access) and acts only through the bound action groups, like any policy. The base gives it:
//   - the privileged-state check (Privileged), with one message for every expert;
//   - name lookups that fail naming the expert and the scene (Require, RequireMocap);
//   - arms bound by joint names, by a joint-name prefix, or as "every arm DoF of the action",
//     each with its site, its DoFs' action rows and addresses, an optional gripper row, a
//     damped-least-squares IK solver over its joints and the solver's warm start (BindArm);
//   - writing an action row: every DoF starts at the observed state (what the expert does not
//     drive holds), then each arm's joints go through the action map (StartRow, WriteArm).
//
// Failure modes: the constructor and BindArm throw rsim::Error naming the expert when the scene
// or the action map lacks what it needs; Privileged throws rsim::Error without the simulator
// state (the runner reports policy_error). Unreachable targets never throw: IK ends at its
// iteration limit and the episode fails on its reward.

#include <cstddef>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include <mujoco/mujoco.h>

#include "policies/policy.h"
#include "policies/scripted/ik.h"
#include "policies/scripted/trajectory.h"

namespace rsim::policies::scripted {

// A gripper's opening in normalised units (NormalisedOpening, WaypointExpert::GripperAction).
inline constexpr double kOpen = 1.0;
inline constexpr double kClosed = 0.0;

// Which DoFs of the action an arm drives with IK.
struct ArmJoints {
  // The joints by name, in IK order; empty: every non-gripper DoF whose joint name starts with
  // `prefix` (every non-gripper DoF when the prefix is empty too), in action order.
  std::vector<std::string> names;
  std::string prefix;
  // How many IK joints the expert was written for (0: any number, at least one).
  std::size_t count = 0;
  // The gripper: a joint name, or "" for "the one gripper DoF matching the prefix" when
  // `gripper` is set.
  bool gripper = false;
  std::string gripper_joint;
};

struct ExpertArm {
  int site = -1;
  std::vector<std::size_t> action_index;  // action row of each IK joint
  std::vector<int> qpos;                  // and its qpos address
  std::vector<int> dofs;                  // and its dof address
  std::optional<std::size_t> gripper;     // action row of the gripper DoF
  std::unique_ptr<SiteIk> ik;
  std::vector<double> q;  // IK solution, warm start of the next solve
  // Set when the arm is bound through a cartesian group (a skill that binds cartesian_delta or
  // cartesian_pose): the expert then sends the group's command for its target pose instead of
  // IK joint targets, and `action_index` is empty. qpos and dofs are the driven joints'.
  const sim::CartesianController* cartesian = nullptr;
  std::size_t cartesian_row = 0;  // the group's first action row

  // Sets q from the state (the warm start at an episode's first action).
  void LoadJoints(const mjData& data);
  // Solves for `target` from the warm start in q; the solution replaces q.
  IkResult Solve(const mjData& data, const IkTarget& target, int max_iterations = -1);
};

class ScriptedExpert : public Policy {
 protected:
  ScriptedExpert(const PolicyContext& context, std::string name);

  const std::string& name() const { return name_; }
  const mjModel& model() const { return model_; }
  const sim::ActionMap& actions() const { return actions_; }
  // The task's control rate (task.yaml; validated positive when the task file is read).
  double control_hz() const { return control_hz_; }

  // The simulator state of `observation`. Throws rsim::Error when it has none.
  const mjData& Privileged(const Observation& observation) const;

  // mj_name2id; throws rsim::Error "NAME: the scene has no TYPE 'what'".
  int Require(mjtObj type, const std::string& what) const;
  // The mocap id of body `body`; throws unless it exists and is a mocap body.
  int RequireMocap(const std::string& body) const;
  // The action row of the DoF of joint `joint`; throws naming the expert and `needs`.
  std::size_t DofOf(const std::string& joint, const std::string& needs) const;

  // An arm over `joints` with IK at site `site`, or, when the action has no joint DoFs for it and
  // binds one cartesian group at `site`, through that group. Throws rsim::Error naming the
  // expert, what it found and `needs` (the action it was written for) when the action does not
  // fit (a cartesian group at another site included).
  ExpertArm BindArm(const std::string& site, const ArmJoints& joints,
                    const std::string& needs) const;

  // One action row of the action's width, every DoF at its observed state value.
  std::span<double> StartRow(const Observation& observation, ActionChunk& chunk) const;
  // Writes joint values `q` (joint units) of `arm` into `row` through the action map.
  void WriteArm(const ExpertArm& arm, std::span<const double> q, std::span<double> row) const;
  // Moves `arm`'s site toward `target`: IK and the joints into `row`, or, for an arm bound
  // through a cartesian group, that group's command for the target pose.
  void DriveArm(ExpertArm& arm, const mjData& data, const IkTarget& target,
                std::span<double> row) const;

  // The gripper opening of the DoF at `row` in normalised units (kOpen .. kClosed), read from
  // the state.
  double NormalisedOpening(const mjData& data, std::size_t row) const;
  // The site's current pose as a trajectory start (opening left at 0 for the caller).
  EePose SitePose(const mjData& data, int site) const;

 private:
  const mjModel& model_;
  const sim::ActionMap& actions_;
  std::string name_;
  double control_hz_;
};

// An expert that follows timed end-effector waypoints with one arm. At the episode's first action
// it loads the arm's joints as the IK warm start and plans (Plan); then every step it aims IK at
// where the hand should be at the end of that control step, writes the arm's joints and sets the
// gripper from the planned opening (GripperAction).
class WaypointExpert : public ScriptedExpert {
 public:
  void Reset(std::uint64_t seed) override;
  void Act(const Observation& observation, ActionChunk& chunk) override;

 protected:
  // The arm: IK at `site` over `joints` (which must name a gripper).
  WaypointExpert(const PolicyContext& context, std::string name, const std::string& site,
                 const ArmJoints& joints, const std::string& needs);

  // Lays out the waypoints after `plan`'s start: the hand's current pose, opening 0 (a planner
  // sets pose(0).gripper to the opening it starts from).
  virtual void Plan(const mjData& data, Trajectory& plan) = 0;
  // The gripper DoF's action value for a planned opening. Default: a normalised opening, clamped
  // to [0, 1].
  virtual double GripperAction(double opening) const;

  const ExpertArm& arm() const { return arm_; }

 private:
  ExpertArm arm_;
  Trajectory plan_;
  bool planned_ = false;
  int start_step_ = 0;
};

// The world position of body `body` / site `site`, and a body's x axis.
Vec3 BodyPos(const mjData& data, int body);
Vec3 SitePos(const mjData& data, int site);
Vec3 BodyAxisX(const mjData& data, int body);

}  // namespace rsim::policies::scripted
