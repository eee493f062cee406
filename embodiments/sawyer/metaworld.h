#pragma once

// Meta-World 3.1.1's own tasks on its unmodified scenes (unpacked under .deps/ by
// scripts/fetch_metaworld.sh). Meta-World's reset is not reproduced from its seed: its goals come
// from the global legacy np.random over 50 pre-sampled variations, its reset steps the hand into
// place twice and writes model fields. Instead a ledger that Meta-World itself wrote
// (scripts/peers/make_metaworld_ledger.py) holds the state after its reset for every episode of
// the suite, and episode i loads entry i, as LIBERO's init-state files are used. The step is
// Meta-World's: the action map moves the mocap body (metaworld_robot.yaml), then the task clips
// it to the task's box, runs the frame skip, mj_rnePostConstraint and mj_forward. The
// observation (Observer) and success (ReferenceTask::Reward) are each environment's.
// tests/embodiments/metaworld_parity_test.cc replays Meta-World's own episodes through it.

#include <array>
#include <cstdint>
#include <filesystem>
#include <map>
#include <mutex>
#include <string>
#include <vector>

#include <mujoco/mujoco.h>

#include "sim/task.h"

namespace rsim::embodiments::sawyer::metaworld {

// Meta-World's 39-D observation: this frame's 18 values (the hand body's position, the claws'
// opening / 0.1 clipped to [0, 1], the object's position and quaternion padded with zeros to 14),
// the previous frame's 18, and the goal.
constexpr std::size_t kFrameSize = 18;
constexpr std::size_t kObservationSize = 2 * kFrameSize + 3;
using Frame = std::array<double, kFrameSize>;
using Observation = std::array<double, kObservationSize>;

// One episode's state after Meta-World's reset.
struct LedgerEntry {
  std::int64_t episode = 0;
  std::uint64_t seed = 0;
  std::int64_t variation = 0;
  std::vector<double> rand_vec, qpos, qvel, qacc_warmstart, ctrl, mocap_pos, mocap_quat;
  double time = 0;
  std::array<double, 3> goal{};  // Meta-World's _target_pos
  Observation obs{};             // the observation its reset returned
  // Model values the reset wrote, other than the welds' eq_data (applied once: task.yaml
  // model_writes): site_pos by site, body_pos and body_quat by body.
  std::map<std::string, std::vector<double>> site_pos, body_pos, body_quat;
  std::map<std::string, std::vector<double>> eq_data;  // by equality index
};

struct Ledger {
  std::filesystem::path file;  // its sha256 is in every result's provenance (scene files)
  std::string task;            // Meta-World's name, e.g. "reach-v3"
  std::string scene;           // sawyer_xyz/<file>.xml
  std::int64_t frame_skip = 0;
  std::int64_t max_path_length = 0;
  double action_scale = 0;
  std::array<double, 3> mocap_low{}, mocap_high{};
  std::vector<LedgerEntry> entries;

  // The entry of the episode with `seed`. Throws rsim::Error naming the ledger and the seeds it
  // holds.
  const LedgerEntry& ForSeed(std::uint64_t seed) const;
  // The same, or null.
  const LedgerEntry* Find(std::uint64_t seed) const;
};

// Reads a ledger. Throws rsim::Error naming the file and the field on a malformed one.
Ledger LoadLedger(const std::filesystem::path& file);

// Which of Meta-World's environments: what its observation reports as the object (obs[4:11])
// and its success rule (evaluate_state's info["success"]).
enum class Env {
  kReach,               // the TCP (the finger pads' mid-point) within 0.05 m of the goal
  kPush,                // the puck within 0.05 m of the goal
  kPickPlace,           // the puck within 0.07 m of the goal
  kDoorOpen,            // the handle within 0.08 m of the goal along x
  kDrawerOpen,          // the handle point within 0.03 m of the goal
  kDrawerClose,         // the handle point within 0.065 m of the goal
  kButtonPressTopdown,  // the button's top within 0.024 m of the goal's height
  kPegInsertSide,       // the peg's head within 0.07 m of the goal, y and z weighted 2
  kWindowOpen,          // the handle within 0.05 m of the goal along x
  kWindowClose,         // the same
};

// Builds the observation as SawyerXYZEnv does, keeping the previous frame. The object's
// quaternion is in the form each environment reports it: MuJoCo's w-first xquat where Meta-World
// reads xquat, SciPy's x-first Rotation.from_matrix(...).as_quat() (its branch and sign) where it
// converts a geom's or site's xmat, zeros where it reports none.
class Observer {
 public:
  // Throws rsim::Error naming the body, geom or site the environment reads that `model` lacks.
  Observer(const mjModel& model, Env env);
  // This frame's 18 values (unclipped).
  Frame Current(const mjData& data) const;
  // obs[4:7] alone, the object's position that the success rules read.
  std::array<double, 3> ObjectPosition(const mjData& data) const;
  // The reset's observation: the previous frame is this one, nothing clipped (Meta-World's reset
  // returns its observation unclipped).
  Observation First(const mjData& data, const std::array<double, 3>& goal);
  // The reset's observation as Meta-World returned it: the ledger's. For drawer-open and the
  // windows its kinematics are one physics step stale (reset_model returns _get_obs() after
  // mj_step, without mj_forward), which no observation of the reset state reproduces; the
  // policy sees it, so rsim's experts start from it.
  Observation Begin(const LedgerEntry& entry);
  // A step's observation, clipped to the observation space: the hand to _HAND_SPACE, the gripper
  // to [-1, 1]. The goal is not clipped: every ledger goal lies inside the task's goal_space
  // (make_metaworld_ledger.py asserts it).
  Observation Next(const mjData& data, const std::array<double, 3>& goal);

 private:
  Observation Stack(const Frame& frame, const std::array<double, 3>& goal) const;

  Env env_;
  int hand_ = -1, right_claw_ = -1, left_claw_ = -1;
  int object_ = -1;  // the body, geom or site whose position the environment reads
  int quat_ = -1;    // the body, geom or site whose orientation it reads (-1: none)
  Frame previous_{};
};

// SciPy's Rotation.from_matrix(m).as_quat() for a rotation matrix (row-major 3x3): x, y, z, w,
// with SciPy's choice of branch and sign, so observations match Meta-World's digit for digit.
std::array<double, 4> ScipyQuatFromMatrix(const double* m);

// A Meta-World task as rsim's runner runs it. Throws rsim::Error when built without a ledger,
// on a scene whose sizes differ from the ledger's, without the welds' eq_data the ledger says
// Meta-World writes (the session applies task.yaml model_writes), with a frame skip other than
// the ledger's, or with a ledger that writes a body or site the scene lacks. Reset and
// ResetModel throw for a seed the ledger lacks; Reset also throws on a model that does not hold
// the episode's model fields (ResetModel writes them).
class ReferenceTask : public sim::Task {
 public:
  ReferenceTask(const sim::TaskSpec& spec, const mjModel& model, Env env);
  // Meta-World's reset writes body_pos, body_quat and site_pos (the goal marker, the drawer's
  // case, the door's frame...): every caller gives each mjData a model of its own.
  bool WritesModelAtReset() const override { return !writes_.empty(); }
  // Restores every field any entry writes to the loaded model's value, then writes the entry's.
  void ResetModel(mjModel& model, std::uint64_t seed) const override;
  void Reset(const mjModel& model, mjData& data, std::uint64_t seed) const override;
  void Step(const mjModel& model, mjData& data, int substeps) const override;
  // 1 on info["success"], else 0 (Meta-World's shaped reward is not reproduced).
  double Reward(const mjModel& model, const mjData& data) const override;
  double max_reward() const override { return 1; }
  // {"ledger_entry", "variation", "goal"}: which ledger entry the reset loaded.
  nlohmann::json ResetDraws(std::uint64_t seed) const override;

  const Ledger& ledger() const { return ledger_; }
  Env env() const { return env_; }

 private:
  // One model field a ledger entry writes: where it lives in mjModel and its loaded value.
  struct ModelField {
    std::string kind, name;  // "body_pos" / "body_quat" / "site_pos", and the body or site
    int offset = 0;          // into model.body_pos, body_quat or site_pos
    std::vector<double> loaded;
  };
  // Adds the fields `entry` writes to writes_. Throws rsim::Error for a body or site the scene
  // lacks or a value of the wrong size.
  void CollectWrites(const mjModel& model, const LedgerEntry& entry);
  static double* FieldIn(mjModel& model, const ModelField& field);
  static const double* FieldIn(const mjModel& model, const ModelField& field);
  static const std::vector<double>* ValueIn(const LedgerEntry& entry, const ModelField& field);

  // The goal of the episode `data` was last reset to. Meta-World keeps it in Python state
  // (_target_pos), not in MuJoCo's; a task may be shared by workers, each with its own mjData,
  // so the goal is kept per mjData.
  std::array<double, 3> GoalOf(const mjData& data) const;

  Env env_;
  Ledger ledger_;
  Observer observer_;  // ObjectPosition() only: const
  std::vector<ModelField> writes_;
  int mocap_ = -1;
  int right_pad_ = -1, left_pad_ = -1;  // sites rightEndEffector, leftEndEffector
  int peg_head_ = -1;                   // site pegHead (peg-insert-side)
  mutable std::mutex goals_mutex_;
  mutable std::map<const mjData*, std::array<double, 3>> goals_;
};

}  // namespace rsim::embodiments::sawyer::metaworld
