#pragma once

// The SO-100 follower's task (scenes/so100_follower/): pick the cube from the table and lift it.

#include <memory>

#include "sim/task.h"

namespace rsim::sim::tasks {

// Grasp the 2.5 cm cube and lift it. Reward stages from the contacts between the cube, the two jaw
// bodies and the table, and the cube's height:
//  1 a jaw touches the cube; 2 both jaws touch it; 3 both touch it and it is off the table;
//  4 a jaw touches it, it is off the table and its centre is at least objects.lift_height_m above
//  its rest height (the keyframe's). Success is stage 4.
std::unique_ptr<Task> CreateSo100PickLift(const TaskSpec& spec, const mjModel& model);

}  // namespace rsim::sim::tasks
