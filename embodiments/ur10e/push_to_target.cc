// The UR10e runs the UR5e's push_to_target task and expert (embodiments/ur5e/) on its own scene:
// both read every length they need from the scene and task.yaml.

#include <memory>

#include "policies/policy.h"
#include "sim/task.h"

namespace rsim::embodiments::ur5e::push_to_target {
std::unique_ptr<sim::Task> CreateTask(const sim::TaskSpec& spec, const mjModel& model);
std::unique_ptr<policies::Policy> CreateExpert(const policies::PolicyContext& context);
}  // namespace rsim::embodiments::ur5e::push_to_target

namespace rsim::embodiments::ur10e::push_to_target {

std::unique_ptr<sim::Task> CreateTask(const sim::TaskSpec& spec, const mjModel& model) {
  return ur5e::push_to_target::CreateTask(spec, model);
}

std::unique_ptr<policies::Policy> CreateExpert(const policies::PolicyContext& context) {
  return ur5e::push_to_target::CreateExpert(context);
}

}  // namespace rsim::embodiments::ur10e::push_to_target
