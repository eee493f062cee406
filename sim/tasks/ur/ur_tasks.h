#pragma once

// push_to_target on rsim's UR5e and UR10e (one class for both scenes, parametrised by the
// TaskSpec): push a free block across the table onto a goal marker with the flat pusher on the
// flange. Reference: benchmarks.md §1.7 (OpenRAL's tabletop_push), 20 Hz as in robosuite.
//
// Scene contract: a free joint `block_joint` and geom `block` (a cube), a mocap body `goal`, a
// geom `table`. task.yaml: randomize.{block_x, block_y, goal_x, goal_y} (m, drawn in that order
// from the seed), objects.block.size_m (the cube's edge; its resting centre height is half of it)
// and objects.success_distance_m (default 0.05).
//
// Reward: 1 on success; otherwise 0.5 * max(0, 1 - d / 0.3), d the block-goal distance in the
// table plane. Success: d <= success_distance_m while the block rests on the table (centre height
// within 0.01 m of its resting height).

#include <memory>

#include "sim/task.h"

namespace rsim::sim::tasks {

std::unique_ptr<Task> CreateUrPushToTarget(const TaskSpec& spec, const mjModel& model);

}  // namespace rsim::sim::tasks
