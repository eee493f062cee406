#pragma once

// The scripted expert for the Sawyer's push task, with privileged access to the simulator
// state. On the first Act of an episode it reads the puck and the goal from
// `observation.privileged` and moves the pusher tip (`tcp`, pointing straight down) to a point
// behind the puck on the goal's far side: first above it, then down to push height. From then on
// it pushes closed-loop: every step it re-reads the puck, aims the tip a little into the puck's
// back along the current puck-to-goal line (so a puck drifting sideways is steered back), moves
// that target at a bounded speed and stops once the puck is on the goal. Joint targets come from
// damped-least-squares IK over the seven arm joints, warm-started from the previous step. It
// acts only through the 7-D joint-position action.
//
// Failure modes: the factory throws rsim::Error when the scene or the action map is not the
// Sawyer's push (no `tcp` site, `puck` or mocap `goal` body, or not 7 arm DoFs). Act throws
// rsim::Error without the privileged state (the runner reports policy_error). An unreachable
// target does not throw; the episode fails on its reward.

#include <memory>

#include "policies/policy.h"

namespace rsim::policies::scripted {

std::unique_ptr<Policy> CreateSawyerPushExpert(const PolicyContext& context);

}  // namespace rsim::policies::scripted
