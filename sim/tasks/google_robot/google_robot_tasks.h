#pragma once

// SimplerEnv's pick coke can (benchmarks.md §1.5) on rsim's Google Robot: grasp the can standing on
// the table and lift it. Reward stages 0-4 from the contacts between the can, the finger links and
// the table, and the can's height:
//   1 a finger touches the can; 2 both fingers touch it; 3 both touch it and it is off the table;
//   4 (success) both fingers touch it and its bottom is at least objects.lift_height_m (0.05 m)
//     above the table top (objects.table_top_z_m).
// Scene contract: free joint `can_joint`, geom `can`, geom `table`, bodies `link_finger_right` and
// `link_finger_left`. task.yaml: randomize.{can_x, can_y} (m, drawn in that order from the seed),
// objects.can.{height_m, radius_m}.

#include <memory>

#include "sim/task.h"

namespace rsim::sim::tasks {

std::unique_ptr<Task> CreateGoogleRobotPickCan(const TaskSpec& spec, const mjModel& model);

}  // namespace rsim::sim::tasks
