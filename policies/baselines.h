#pragma once

// Baseline policies that read no images and no simulator state, for floors in the results:
//  - zero:   the all-zero action every step (ALOHA: every joint target 0, grippers closed);
//  - hold:   the first observation's state repeated, i.e. hold the reset pose;
//  - random: each DoF uniform over its actuator's ctrlrange, mapped to action units (a DoF
//            without a ctrlrange draws from [-1, 1] action units), from a SplitMix64 stream
//            seeded by Reset's seed, one fresh draw per step.
// Each returns one row per Act.
//
// Failure modes: none at construction. Act throws rsim::Error when the observation's state does
// not have one value per action DoF (hold needs it; zero and random only size the row).

#include <memory>

#include "policies/policy.h"

namespace rsim::policies {

std::unique_ptr<Policy> CreateZeroPolicy(const PolicyContext& context);
std::unique_ptr<Policy> CreateHoldPolicy(const PolicyContext& context);
std::unique_ptr<Policy> CreateRandomPolicy(const PolicyContext& context);

}  // namespace rsim::policies
