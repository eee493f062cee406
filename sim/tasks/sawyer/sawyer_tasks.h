#pragma once

// The Sawyer's Meta-World-like task (reference: benchmarks.md §1.4): push a puck onto a goal
// marked on the table. Success when the puck's centre is within 0.05 m of the goal in the table
// plane; the reward is 1 at success and a shaped 0.5 * clip(1 - (d - 0.05) / 0.3, 0, 1) below it.

#include <memory>

#include "sim/task.h"

namespace rsim::sim::tasks {

std::unique_ptr<Task> CreateSawyerPush(const TaskSpec& spec, const mjModel& model);

}  // namespace rsim::sim::tasks
