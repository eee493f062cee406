#include <algorithm>

#include "manifest/error.h"
#include "manifest/field_reader.h"
#include "sim/task.h"
#include "sim/tasks/aloha/aloha_tasks.h"
#include "sim/tasks/franka_panda/franka_panda_tasks.h"
#include "sim/tasks/google_robot/google_robot_tasks.h"
#include "sim/tasks/pusht/pusht_tasks.h"
#include "sim/tasks/sawyer/sawyer_tasks.h"
#include "sim/tasks/so100_follower/so100_follower_tasks.h"
#include "sim/tasks/ur/ur_tasks.h"
#include "sim/tasks/widowx/widowx_tasks.h"

namespace rsim::sim {

// To add a task: write sim/tasks/<embodiment>/..., add scenes/<embodiment>/<task>/{scene.xml,
// task.yaml}, then add ONE line below.
const std::vector<TaskEntry>& BuiltinTasks() {
  static const std::vector<TaskEntry> kTasks = {
      {"insertion", "aloha", "peg into socket, mid-air (ACT)", &tasks::CreateAlohaInsertion},
      {"transfer_cube", "aloha", "hand the cube from the right arm to the left (ACT)",
       &tasks::CreateAlohaTransferCube},
      {"pick_place", "franka_panda", "cube into the basket (LIBERO-style)",
       &tasks::CreateFrankaPickPlace},
      {"pick_can", "google_robot", "pick up the coke can (SimplerEnv)",
       &tasks::CreateGoogleRobotPickCan},
      {"push_t", "pusht", "push the T block onto its goal pose (gym-pusht)",
       &tasks::CreatePushtPushT},
      {"push", "sawyer", "push the puck onto the goal (Meta-World push-v3-like)",
       &tasks::CreateSawyerPush},
      {"pick_lift", "so100_follower", "lift the cube 5 cm (SO-100)", &tasks::CreateSo100PickLift},
      {"push_to_target", "ur10e", "push the block onto the goal", &tasks::CreateUrPushToTarget},
      {"push_to_target", "ur5e", "push the block onto the goal", &tasks::CreateUrPushToTarget},
      {"put_on_towel", "widowx", "spoon onto the towel (Bridge)", &tasks::CreateWidowxPutOnTowel},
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
