#pragma once

// A task: a scene plus everything non-physical (episode length, control rate, reset
// randomisation, reward, success), described by scenes/<embodiment>/<task>/task.yaml and
// implemented by one class registered in sim/task_registry.cc (one line per task).

#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <mujoco/mujoco.h>
#include <nlohmann/json.hpp>

namespace rsim::sim {

struct TaskSpec {
  std::string name;  // task.yaml `task`
  std::string embodiment;
  std::string description;
  std::filesystem::path file;        // task.yaml
  std::filesystem::path scene_xml;   // resolved
  std::filesystem::path robot_file;  // scenes/<embodiment>/robot.yaml
  double control_hz = 0;
  std::int64_t episode_steps = 0;
  std::string keyframe;   // reset keyframe in scene.xml
  int keyframe_line = 0;  // where task.yaml names it (1-based; 0: not from a file)
  int keyframe_column = 0;
  nlohmann::json objects;    // object sizes (documentation and task parameters)
  nlohmann::json randomize;  // ranges, e.g. {"cube_x": [0, 0.2], ...}

  // Physics steps per control step: round(1 / (control_hz * timestep)). Throws rsim::Error if
  // the control period is not a whole number of physics steps.
  int Substeps(const mjModel& model) const;
};

// Parses task.yaml. Throws rsim::InputError (file:line:col) on bad input.
TaskSpec LoadTaskSpec(const std::filesystem::path& task_yaml);

class Task {
 public:
  virtual ~Task() = default;
  // Puts `data` in the initial state of the episode with `seed`: the keyframe, object poses
  // drawn from the seed (and nothing else), ctrl at the keyframe's, then mj_forward.
  virtual void Reset(const mjModel& model, mjData& data, std::uint64_t seed) const = 0;
  // The reward of the current state, in [0, max_reward()].
  virtual double Reward(const mjModel& model, const mjData& data) const = 0;
  virtual double max_reward() const = 0;
  // The reward at or above which a step counts as a success: max_reward() unless a task succeeds
  // below its best reward (PushT: reward = coverage in [0, 1], success at coverage >= 0.95).
  virtual double SuccessThreshold() const { return max_reward(); }
  bool IsSuccess(double reward) const { return reward >= SuccessThreshold(); }
};

struct TaskEntry {
  std::string_view name;
  std::string_view embodiment;
  std::string_view summary;
  // Builds the task for a compiled scene; throws rsim::Error if the scene lacks what it needs.
  std::unique_ptr<Task> (*create)(const TaskSpec& spec, const mjModel& model);
};

// Every task, one line each, sorted by embodiment then name.
const std::vector<TaskEntry>& BuiltinTasks();
// The entry for (embodiment, task); throws rsim::InputError listing the embodiment's tasks.
const TaskEntry& FindTask(std::string_view embodiment, std::string_view name);

}  // namespace rsim::sim
