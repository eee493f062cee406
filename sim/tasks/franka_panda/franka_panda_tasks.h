#pragma once

// The Franka Panda's LIBERO-style task (reference: benchmarks.md §1.3). The reward is a stage
// 0-3 read from the cube's contacts and its pose in the basket's frame; success is stage 3.

#include <memory>

#include "sim/task.h"

namespace rsim::sim::tasks {

// Pick the cube up and place it into the basket.
//  1 both fingers touch the cube and it is off the table; 2 the cube's centre is above the
//  basket's inner floor area and off the table; 3 the cube rests inside the basket (centre over
//  the inner floor and below the rim, touching the basket, slower than 5 cm/s) and neither
//  finger touches it.
std::unique_ptr<Task> CreateFrankaPickPlace(const TaskSpec& spec, const mjModel& model);

}  // namespace rsim::sim::tasks
