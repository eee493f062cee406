#pragma once

// Scripted expert for put_on_towel on rsim's WidowX 250 s (SimplerEnv Bridge's "put the spoon on
// the towel"), with privileged access to the simulator state. On the first Act of an episode it
// reads the spoon's and the towel's poses from `observation.privileged` and lays out timed
// waypoints for the `gripper_site` (between the pads) and the normalised gripper opening:
//   0.0-1.6 s  from the start pose to 8 cm above the spoon, gripper pointing straight down and
//              opening; the closing axis across the spoon (of the two, the one nearer the arm's
//              natural closing direction);
//   1.6-2.6 s  down to the spoon (the site 2 mm above its centre);
//   2.6-3.6 s  close (action 0), then hold;
//   3.6-4.6 s  up 8 cm;
//   4.6-6.4 s  over to 6 cm above the towel centre's drop point, the hand turning with the waist;
//   6.4-7.4 s  down until the spoon is 4 mm above the towel top;
//   7.4-8.0 s  open (action 1);
//   8.0-9.0 s  straight up 8 cm, then hold (the episode is 12 s at 5 Hz).
// Every control step (5 Hz) it interpolates the waypoints (linear in position and opening, slerp
// in orientation), solves damped least squares IK over the six arm joints (full orientation,
// warm-started from the previous solution) and returns one 7-D action row (six joint angles in
// rad, then the gripper: 0 closed, 1 open). It acts only through the action; it never writes the
// simulator, and it ignores the seed (deterministic).
//
// Failure modes: the factory throws rsim::Error when the scene lacks `gripper_site`, the `spoon`
// or `towel` geoms, or when the action map lacks one of the six arm joints or the gripper DoF. Act
// throws rsim::Error without privileged state (the runner reports policy_error). An unreachable
// waypoint does not throw: the arm goes as near as the IK gets and the episode fails on its reward.

#include <memory>

#include "policies/policy.h"

namespace rsim::policies::scripted {

std::unique_ptr<Policy> CreateWidowxPutOnTowelExpert(const PolicyContext& context);

}  // namespace rsim::policies::scripted
