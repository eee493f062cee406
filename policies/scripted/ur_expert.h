#pragma once

// Scripted expert for push_to_target on rsim's UR5e and UR10e (one expert for both arms), with
// privileged access to the simulator state. Every control step it reads the block, the goal
// marker and the pusher site from `observation.privileged` and runs a small closed-loop state
// machine on the pusher's target:
//   approach: 10 cm above a point 5 cm behind the block on the goal-block line;
//   descend:  down to the block's centre height there;
//   push:     the paddle's face a little inside the block's back face, so it drives the block
//             towards the goal; the line is re-aimed every step, and the paddle turns with it;
//   retreat:  up to the approach height when the block slips off the paddle (too far to the side,
//             or the pusher ahead of the block), then approach again.
// The commanded pusher target moves towards the state's target at a bounded speed; damped least
// squares IK on the `pusher` site (paddle face normal along the push line, tool pointing down)
// turns it into joint targets, to which the expert adds gravity feed-forward (qfrc_bias / kp) so
// the stiff-but-not-rigid servos land where the IK asked. It acts only through the 6-D action.
//
// Failure modes: the factory throws rsim::Error when the scene lacks the `pusher` site, the
// `block_joint` joint or the `goal` mocap body, or when the action map is not one 6-DoF arm
// group. Act throws rsim::Error without privileged state (the runner reports policy_error). An
// unreachable target does not throw: the arm goes as near as the IK gets and the episode fails on
// its reward.

#include <memory>

#include "policies/policy.h"

namespace rsim::policies::scripted {

std::unique_ptr<Policy> CreatePushToTargetExpert(const PolicyContext& context);

}  // namespace rsim::policies::scripted
