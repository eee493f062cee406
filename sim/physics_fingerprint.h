#pragma once

// MuJoCo's behavioural fingerprint: a hash of the trajectory of one fixed probe model, so a
// record can say which physics computed it more precisely than a version string (a MuJoCo built
// with other flags, or a patched one, steps differently under the same version).

#include <string>

namespace rsim::sim {

// 16 hex digits over the qpos, qvel and contact count of every step of a 300-step rollout of an
// inline model: a box and a capsule falling onto a plane with friction, and a two-joint arm on
// position servos driven by a fixed, integer-built control sequence. About a millisecond; throws
// rsim::Error only if MuJoCo rejects the probe, which is a bug.
std::string PhysicsFingerprint();

}  // namespace rsim::sim
