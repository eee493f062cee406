#pragma once

// Meta-World 3.1.1's own tasks on its unmodified scenes (unpacked under .deps/ by
// scripts/fetch_metaworld.sh). Meta-World's reset is not reproduced from its seed: its goals come
// from the global legacy np.random over 50 pre-sampled variations, its reset steps the hand into
// place twice and writes model fields. Instead a ledger that Meta-World itself wrote
// (scripts/peers/make_metaworld_ledger.py) holds the state after its reset for every episode of
// the suite, and episode i loads entry i, as LIBERO's init-state files are used. The step is
// Meta-World's: the action map moves the mocap body (metaworld_robot.yaml), then the task clips
// it to the task's box, runs the frame skip, mj_rnePostConstraint and mj_forward.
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

// One episode's state after Meta-World's reset.
struct LedgerEntry {
  std::int64_t episode = 0;
  std::uint64_t seed = 0;
  std::int64_t variation = 0;
  std::vector<double> rand_vec, qpos, qvel, qacc_warmstart, ctrl, mocap_pos, mocap_quat;
  double time = 0;
  std::array<double, 3> goal{};  // Meta-World's _target_pos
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

// Which of Meta-World's success rules (evaluate_state's info["success"]).
enum class Goal {
  kReach,      // the TCP (the finger pads' mid-point) within 0.05 m of the goal
  kPush,       // the object within 0.05 m of the goal
  kPickPlace,  // the object within 0.07 m of the goal
};

// A Meta-World task as rsim's runner runs it. Throws rsim::Error when built without a ledger,
// on a scene whose sizes differ from the ledger's, without the welds' eq_data the ledger says
// Meta-World writes (the session applies task.yaml model_writes), with a frame skip other than
// the ledger's, or with per-episode model writes this version cannot apply (body poses, which
// would need a model per worker). Reset throws for a seed the ledger lacks.
class ReferenceTask : public sim::Task {
 public:
  ReferenceTask(const sim::TaskSpec& spec, const mjModel& model, Goal goal);
  void Reset(const mjModel& model, mjData& data, std::uint64_t seed) const override;
  void Step(const mjModel& model, mjData& data, int substeps) const override;
  // 1 on info["success"], else 0 (Meta-World's shaped reward is not reproduced).
  double Reward(const mjModel& model, const mjData& data) const override;
  double max_reward() const override { return 1; }
  // {"ledger_entry", "variation", "goal"}: which ledger entry the reset loaded.
  nlohmann::json ResetDraws(std::uint64_t seed) const override;

  const Ledger& ledger() const { return ledger_; }

 private:
  // The goal of the episode `data` was last reset to. Meta-World keeps it in Python state
  // (_target_pos), not in MuJoCo's; rsim's tasks are shared by workers, each with its own
  // mjData, so the goal is kept per mjData.
  std::array<double, 3> GoalOf(const mjData& data) const;

  Goal goal_;
  Ledger ledger_;
  int mocap_ = -1;
  int right_pad_ = -1, left_pad_ = -1;  // sites rightEndEffector, leftEndEffector
  int object_ = -1;                     // body obj
  mutable std::mutex goals_mutex_;
  mutable std::map<const mjData*, std::array<double, 3>> goals_;
};

// Meta-World's obs[0:3], the hand body's position, and the TCP (tcp_center).
std::array<double, 3> HandPos(const mjModel& model, const mjData& data);

}  // namespace rsim::embodiments::sawyer::metaworld
