#pragma once

// Scripted expert for pick_can on rsim's Google Robot (SimplerEnv's pick coke can), with
// privileged access to the simulator state. Every control step (3 Hz) it reads the can and the
// `tcp` site from `observation.privileged` and runs a small state machine:
//   reach:   gripper pointing down, fingers open, 10 cm above the can's top (tracking the can);
//   descend: the TCP to just below the can's centre height, fingers open;
//   close:   fingers closed (action 0), position held, for three control steps;
//   lift:    straight up 15 cm, fingers closed.
// The commanded TCP moves towards the phase's target at a bounded speed, and damped least squares
// IK over the seven arm joints (full orientation, warm-started from the previous solution) turns it
// into joint targets, plus a small integral of the joint error once the command has stopped (the
// servos have a friction dead band). It acts only through the 8-D action (7 arm joints in radians,
// then the normalised gripper: 1 open, 0 closed).
//
// Failure modes: the factory throws rsim::Error when the scene lacks the `tcp` site or the
// `can_joint` joint, or when the action map is not seven arm DoFs plus one gripper DoF. Act throws
// rsim::Error without privileged state (the runner reports policy_error). An unreachable target
// does not throw: the arm goes as near as the IK gets and the episode fails on its reward.

#include <memory>

#include "policies/policy.h"

namespace rsim::policies::scripted {

std::unique_ptr<Policy> CreatePickCanExpert(const PolicyContext& context);

}  // namespace rsim::policies::scripted
