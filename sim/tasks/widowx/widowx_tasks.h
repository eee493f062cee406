#pragma once

// The WidowX 250 s task (scenes/widowx/): SimplerEnv Bridge's "put the spoon on the towel".

#include <memory>

#include "sim/task.h"

namespace rsim::sim::tasks {

// Pick the spoon and put it down on the towel. Reward stages from the contacts between the spoon,
// the two finger bodies, the table and the towel, and the spoon's pose:
//  1 a finger touches the spoon; 2 both fingers touch it; 3 both touch it and it is off the table;
//  4 the spoon rests on the towel, released: its centre lies inside the towel's rectangle (in the
//  towel's frame), it touches the towel, its centre is at most objects.rest_tolerance_m above its
//  resting height on the towel's top, and no finger touches it. Success is stage 4, judged at the
//  step.
std::unique_ptr<Task> CreateWidowxPutOnTowel(const TaskSpec& spec, const mjModel& model);

}  // namespace rsim::sim::tasks
