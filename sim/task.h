#pragma once

// A task: a scene plus everything non-physical (episode length, control rate, reset
// randomisation, reward, success), described by embodiments/<embodiment>/<task>/task.yaml and
// implemented by a class in the embodiment's folder (embodiments/registry.h lists them).

#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <mujoco/mujoco.h>
#include <nlohmann/json.hpp>

#include "sim/mujoco_ptr.h"

namespace rsim::sim {

// A scene that is not rsim's: the package it comes from, where a set-up script unpacked it, and
// the sha256 of every file it ships (sha256sum's format, paths relative to `root`), which the
// session checks before loading it (eval/session.h).
struct ReferenceScene {
  std::string package;           // the PyPI name, e.g. "gym-aloha"
  std::string version;           // pinned, e.g. "0.1.5"
  std::filesystem::path root;    // resolved: where the package's files were unpacked
  std::filesystem::path hashes;  // resolved: the sha256 list
  std::string fetch;             // the command that unpacks it, for error messages
};

struct TaskSpec {
  std::string name;  // task.yaml `task`
  std::string embodiment;
  std::string description;
  std::filesystem::path file;        // task.yaml
  std::filesystem::path scene_xml;   // resolved
  std::filesystem::path robot_file;  // task.yaml `robot`, default <embodiment folder>/robot.yaml
  double control_hz = 0;
  std::int64_t episode_steps = 0;
  std::string keyframe;   // reset keyframe in scene.xml ("": the task resets without one)
  int keyframe_line = 0;  // where task.yaml names it (1-based; 0: not from a file)
  int keyframe_column = 0;
  nlohmann::json objects;    // object sizes (documentation and task parameters)
  nlohmann::json randomize;  // ranges, e.g. {"cube_x": [0, 0.2], ...}
  // Set when the scene is another project's, loaded as its package ships it (gym-aloha's).
  std::optional<ReferenceScene> reference_scene;
  // An initial-state ledger (resolved): the reference's own state after each episode's reset,
  // written by a script that runs the reference (Meta-World's), which the task's reset loads.
  std::optional<std::filesystem::path> ledger;
  // Model values the reference writes before any episode, applied once when the model is loaded
  // (ApplyModelWrites): {"eq_data": {"0": [11 numbers]}} (Meta-World's reset_mocap_welds).
  nlohmann::json model_writes;

  // Physics steps per control step: round(1 / (control_hz * timestep)). Throws rsim::Error if
  // the control period is not a whole number of physics steps.
  int Substeps(const mjModel& model) const;

  // The number at JSON pointer `pointer` of the `objects` block, e.g. "/block/size_m/0": sizes
  // that tasks and experts read instead of copying them. Throws rsim::Error naming task.yaml
  // when it is missing or not a number.
  double ObjectNumber(const std::string& pointer) const;
};

// Parses task.yaml. Throws rsim::InputError (file:line:col) on bad input.
TaskSpec LoadTaskSpec(const std::filesystem::path& task_yaml);

// Writes spec.model_writes into `model` (once, right after loading, before any mjData is made).
// Throws rsim::Error naming task.yaml for an equality index past the model's or a wrong length.
void ApplyModelWrites(const TaskSpec& spec, mjModel& model);

// A task's model as every caller needs it: its scene confined to the reference package's root
// (a reference scene) or to `own_root` (rsim's scenes; empty: unconfined), then ApplyModelWrites.
// Throws as LoadModel and ApplyModelWrites.
ModelPtr LoadTaskModel(const TaskSpec& spec, const std::filesystem::path& own_root);

// A copy of `model` that its holder may write (Task::ResetModel). Throws rsim::Error when MuJoCo
// cannot allocate it.
ModelPtr CopyModel(const mjModel& model);

class Task {
 public:
  virtual ~Task() = default;
  // Puts `data` in the initial state of the episode with `seed`: the keyframe, object poses
  // drawn from the seed (and nothing else), ctrl at the keyframe's, then mj_forward.
  virtual void Reset(const mjModel& model, mjData& data, std::uint64_t seed) const = 0;
  // Whether the episode's model differs from the loaded one: the reference writes model fields
  // at reset (Meta-World moves its drawer, door, window and goal marker by body_pos and
  // site_pos). Callers of such a task keep a model of their own per mjData (CopyModel) and call
  // ResetModel on it before Reset; EpisodeRunner does.
  virtual bool WritesModelAtReset() const { return false; }
  // Writes the model fields of the episode with `seed` into `model`, the caller's own copy.
  // Throws rsim::Error as Reset does for a seed it cannot reset to.
  virtual void ResetModel(mjModel& /*model*/, std::uint64_t /*seed*/) const {}
  // The reward of the current state, in [0, max_reward()].
  virtual double Reward(const mjModel& model, const mjData& data) const = 0;
  virtual double max_reward() const = 0;
  // One control step after ctrl is written: `substeps` mj_step by default. A reference task
  // steps as its reference does (gym-aloha: dm_control's legacy step). MuJoCo calls only: the
  // runner calls it inside a guard that longjmps on a MuJoCo error.
  virtual void Step(const mjModel& model, mjData& data, int substeps) const {
    for (int s = 0; s < substeps; ++s) mj_step(&model, &data);
  }
  // What the reset drew for `seed`, recorded with each episode so anyone can hold it against
  // the reference's own sampler (gym-aloha: the objects' qpos, full precision). Default: null.
  virtual nlohmann::json ResetDraws(std::uint64_t /*seed*/) const { return nullptr; }
  // The reward at or above which a step counts as a success: max_reward() unless a task succeeds
  // below its best reward (PushT: reward = coverage in [0, 1], success at coverage >= 0.95).
  virtual double SuccessThreshold() const { return max_reward(); }
  bool IsSuccess(double reward) const { return reward >= SuccessThreshold(); }
};

}  // namespace rsim::sim
