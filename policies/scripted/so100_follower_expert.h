#pragma once

// Scripted expert for pick_lift on rsim's SO-100 follower, with privileged access to the simulator
// state. On the first Act of an episode it reads the cube's pose from `observation.privileged` and
// lays out timed waypoints for the `gripper_site` (between the jaws) and the jaw angle:
//   0.0-1.0 s  from the start pose to 6 cm above the cube, jaw pointing straight down, opening to
//              1 rad; the jaw's closing axis turns onto the cube face nearest the arm's natural
//              closing direction (so the jaws close flat on two faces whatever the cube's yaw);
//   1.0-1.8 s  down to the cube (the site 3 mm above its centre);
//   1.8-2.3 s  the jaw closes to -0.17 rad, just inside its lower limit (squeezing the cube);
//   2.5-3.5 s  straight up 8 cm, then hold.
// Every control step it interpolates the waypoints (linear in position and jaw angle, slerp in
// orientation), solves damped least squares IK over the five arm joints (full orientation,
// warm-started from the previous solution) and returns one 6-D action row (joint angles in rad,
// the jaw angle last). It acts only through the action; it never writes the simulator, and it
// ignores the seed (deterministic).
//
// Failure modes: the factory throws rsim::Error when the scene lacks `gripper_site` or the
// `cube` body, or when the action map lacks one of the six so100 joints. Act throws rsim::Error
// without privileged state (the runner reports policy_error). An unreachable waypoint does not
// throw: the arm goes as near as the IK gets and the episode fails on its reward.

#include <memory>

#include "policies/policy.h"

namespace rsim::policies::scripted {

std::unique_ptr<Policy> CreateSo100PickLiftExpert(const PolicyContext& context);

}  // namespace rsim::policies::scripted
