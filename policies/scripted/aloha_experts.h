#pragma once

// Scripted experts for ALOHA's two ACT tasks (benchmarks.md §1.1), with privileged access to
// the simulator state. On the first Act of an episode each expert reads the object poses from
// `observation.privileged` and lays out timed end-effector waypoints (site position,
// orientation, normalised gripper opening) for both arms; every step it interpolates them,
// solves inverse kinematics for both arms on its own scratch state and returns one row of the
// 14-D action (joint targets, grippers 0 closed .. 1 open). Later in the episode it re-reads
// the object poses to correct the hand-over (transfer_cube) and the peg's alignment on the
// socket axis (insertion). It acts only through the action: it never writes the simulator.
//
// The first reach of each arm runs in joint space to an IK solution chosen on the unflipped
// wrist branch; the rest is Cartesian IK warm-started from the previous step. The experts ignore
// the seed (they are deterministic) and keep references to the context's model and action map,
// which must outlive them.
//
// Failure modes: the factories throw rsim::Error when the scene or action map is not ALOHA's
// (a missing gripper site, object body, or arm / gripper DoF). Act throws rsim::Error when the
// observation carries no privileged state (the runner reports policy_error); an unreachable
// waypoint does not throw: the arm goes as near as the IK gets, and the episode fails on its
// reward.

#include <memory>

#include "policies/policy.h"

namespace rsim::policies::scripted {

// Right arm grasps the cube (gripper tilted 75 deg), carries it to (0, 0.5, 0.25); the left arm
// comes in along +x with its fingers vertical, closes on it, and the right arm lets go.
std::unique_ptr<Policy> CreateTransferCubeExpert(const PolicyContext& context);

// Left arm grasps the socket from above, right arm the peg 3 cm off its centre; both lift and
// meet; the peg is aligned on the socket's axis from the measured poses and pushed in to the pin.
std::unique_ptr<Policy> CreateInsertionExpert(const PolicyContext& context);

}  // namespace rsim::policies::scripted
