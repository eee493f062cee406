#pragma once

// The scripted expert for the Franka Panda's pick_place task, with privileged access to the
// simulator state. On the first Act of an episode it reads the cube's and the basket's poses
// from `observation.privileged` and lays out timed waypoints for the grasp point (`grip_site`):
// above the cube, down, close, lift, over the basket, down, open, up. Every step it interpolates
// them (linearly in position and opening, by slerp in orientation), solves damped-least-squares
// IK over the seven arm joints warm-started from the previous step, and returns one row of the
// 8-D action (seven joint targets, gripper 0 closed .. 1 open). It acts only through the action.
//
// Failure modes: the factory throws rsim::Error when the scene or the action map is not the
// Panda's pick_place (no `grip_site`, `cube` or `basket`, or no arm and gripper DoFs: the
// expert needs both groups bound, as `rsim run --embodiment franka_panda` does). Act throws
// rsim::Error without the privileged state (the runner reports policy_error). An unreachable
// waypoint does not throw; the episode fails on its reward.

#include <memory>

#include "policies/policy.h"

namespace rsim::policies::scripted {

std::unique_ptr<Policy> CreateFrankaPickPlaceExpert(const PolicyContext& context);

}  // namespace rsim::policies::scripted
