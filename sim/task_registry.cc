#include <algorithm>

#include "manifest/error.h"
#include "manifest/field_reader.h"
#include "sim/task.h"
#include "sim/tasks/aloha/aloha_tasks.h"

namespace rsim::sim {

// To add a task: write sim/tasks/<embodiment>/..., add scenes/<embodiment>/<task>/{scene.xml,
// task.yaml}, then add ONE line below.
const std::vector<TaskEntry>& BuiltinTasks() {
  static const std::vector<TaskEntry> kTasks = {
      {"insertion", "aloha", "peg into socket, mid-air (ACT)", &tasks::CreateAlohaInsertion},
      {"transfer_cube", "aloha", "hand the cube from the right arm to the left (ACT)",
       &tasks::CreateAlohaTransferCube},
  };
  return kTasks;
}

const TaskEntry& FindTask(std::string_view embodiment, std::string_view name) {
  std::vector<std::string> names;
  for (const TaskEntry& entry : BuiltinTasks()) {
    if (entry.embodiment != embodiment) continue;
    if (entry.name == name) return entry;
    names.emplace_back(entry.name);
  }
  Diagnostic d;
  d.file = "--task";
  d.what = "no task '" + std::string(name) + "' for embodiment '" + std::string(embodiment) + "'";
  d.expected =
      names.empty() ? "an embodiment with tasks" : "one of " + manifest::JoinChoices(names);
  if (std::string near = manifest::ClosestMatch(name, names); !near.empty()) {
    d.hint = "did you mean '" + near + "'?";
  }
  throw InputError({d});
}

}  // namespace rsim::sim
