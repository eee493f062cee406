#pragma once

// ALOHA's two ACT tasks (reference: benchmarks.md §1.1). Rewards are stages 0-4 read from the
// contacts between the objects, the finger links and the table; success is stage 4.

#include <memory>

#include "sim/task.h"

namespace rsim::sim::tasks {

// Right arm picks the cube and hands it to the left gripper.
//  1 right gripper touches the cube; 2 and the cube is off the table; 3 left gripper touches
//  it; 4 left gripper holds it off the table.
std::unique_ptr<Task> CreateAlohaTransferCube(const TaskSpec& spec, const mjModel& model);

// Left arm picks the socket, right arm the peg; insert mid-air.
//  1 both grippers touch their objects; 2 both objects are off the table; 3 the peg touches the
//  socket with both off the table; 4 the peg touches the pin inside the socket.
std::unique_ptr<Task> CreateAlohaInsertion(const TaskSpec& spec, const mjModel& model);

}  // namespace rsim::sim::tasks
