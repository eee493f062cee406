#pragma once

// The embodiments this binary knows. Each is a folder embodiments/<name>/ holding its scene data
// (robot.xml, robot.yaml, NOTES.md) and one folder per task (<task>/scene.xml, <task>/task.yaml),
// and the C++ of its tasks and scripted experts, which define, by convention,
//   rsim::embodiments::<name>::<task>::CreateTask   (the task, a sim::Task)
//   rsim::embodiments::<name>::<task>::CreateExpert (its privileged scripted expert)
// CMake generates the registry table from the folders at configure time
// (cmake/RsimEmbodiments.cmake), so no list is kept by hand: adding an embodiment is adding its
// folder (docs/adding-an-embodiment.md). Everything that names embodiments derives from the
// registry: manifests' canonical embodiment tags, the schema enums, the compatibility matrix's
// columns, `rsim list`. Tasks are keyed by (embodiment, task): two embodiments may both have a
// task `push`.

#include <filesystem>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include <mujoco/mujoco.h>

#include "policies/policy.h"
#include "sim/task.h"

namespace rsim::embodiments {

using TaskFactory = std::unique_ptr<sim::Task> (*)(const sim::TaskSpec& spec, const mjModel& model);
using ExpertFactory = std::unique_ptr<policies::Policy> (*)(const policies::PolicyContext& context);

// One task of an embodiment and its scripted expert.
struct TaskRegistration {
  std::string name;  // the folder <embodiment>/<name>/ and task.yaml's `task`
  // Builds the task for a compiled scene; throws rsim::Error if the scene lacks what it needs.
  TaskFactory create = nullptr;
  // The task's expert as a policy: `scripted_<task>`, also reached as `--policy scripted`.
  policies::PolicyEntry expert;
};

// A task from its folder name and its two factories.
TaskRegistration MakeTask(std::string name, TaskFactory task, ExpertFactory expert);

struct Embodiment {
  std::string name;  // the folder's name and the manifest embodiment tag
  // Where its data lives; empty: <workspace>/embodiments/<name> (the shipped ones).
  std::filesystem::path data_dir;
  std::vector<TaskRegistration> tasks;
};

class Registry {
 public:
  // Sorts the embodiments by name and their tasks by name.
  explicit Registry(std::vector<Embodiment> embodiments);

  const std::vector<Embodiment>& embodiments() const { return embodiments_; }
  // The embodiment names, sorted: the canonical embodiment tags.
  const std::vector<std::string>& names() const { return names_; }

  // Throws rsim::InputError (at `where`, e.g. "--embodiment") listing the embodiments.
  const Embodiment& Find(std::string_view embodiment,
                         const std::string& where = "--embodiment") const;
  // The entry for (embodiment, task); throws rsim::InputError listing the embodiment's tasks.
  const TaskRegistration& FindTask(std::string_view embodiment, std::string_view task) const;

  // The policy `name` on (embodiment, task): "scripted", or the task's expert by its own name,
  // is the task's scripted expert; any other name is a built-in policy that serves every task
  // (policies/registry.cc). Throws rsim::InputError listing the policies that serve the task
  // (and naming the task an expert of another task serves).
  const policies::PolicyEntry& FindPolicy(std::string_view name, std::string_view embodiment,
                                          std::string_view task) const;

 private:
  std::vector<Embodiment> embodiments_;
  std::vector<std::string> names_;
};

// The registry generated from embodiments/*/ (the shipped embodiments).
const Registry& Builtin();

}  // namespace rsim::embodiments
