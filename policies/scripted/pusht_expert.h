#pragma once

// The scripted PushT expert (benchmarks.md section 1.2): a push planner that searches with the
// simulator itself (privileged). It plans on scratch copies of the simulator state (mj_copyData
// into an mjData it owns) and acts only through the action, PushT's absolute pusher target in
// [0, 512]^2 units.
//
// It repeats one push at a time:
//  1. choose: sample pushes (a contact point on the T's outline, a direction within 0.6 rad of
//     the inward normal, a length and a speed), simulate each from the current block pose with
//     the pusher put at its start point, and keep the one that brings the T's corners closest to
//     the goal's (RMS over the 8 rectangle corners, plus a small charge per unit of travel);
//  2. travel: go to the push's start point around the T (a retreat from the block, then an arc
//     about its centre of mass when the straight way is blocked), at 20 units per step;
//  3. push: from the exact current state, simulate variations of the chosen push and execute
//     the best one open loop, stopped at its best step (or at the first step whose coverage
//     reaches 0.95). The simulation is deterministic, so the executed push ends where the plan
//     did; if the block strays from the prediction the expert replans.
//
// Its randomness (the sampled pushes) derives from the episode seed. Cost: a choose step
// simulates 128 short pushes (up to about 25k physics steps of this 5-DoF scene), a push step
// 40 variations; the other steps only pop the plan. Measured on the 2-core development machine
// under load: 3-6 ms per control step on average, 156 ms for the slowest step over 20 episodes.
//
// Failure modes: the factory throws rsim::Error when the scene is not PushT's (missing pusher
// or block joints, no goal marker) or the action map is not the 2-DoF pusher. Act throws
// rsim::Error when the observation carries no privileged state (the runner reports
// policy_error).

#include <memory>

#include "policies/policy.h"

namespace rsim::policies::scripted {

std::unique_ptr<Policy> CreatePushTExpert(const PolicyContext& context);

}  // namespace rsim::policies::scripted
