#pragma once

// rsim's experts for Meta-World's tasks: the strategies of Meta-World's own scripted policies
// (metaworld/policies/sawyer_*_v3_policy.py: their waypoints, gains and grip efforts), written for
// rsim. They read what Meta-World's observation holds: the hand position clipped to the hand
// space, the object position, and the episode's goal (the ledger's, for the episode's seed).

#include <array>
#include <memory>

#include "embodiments/sawyer/metaworld.h"
#include "policies/scripted/expert.h"

namespace rsim::embodiments::sawyer::metaworld {

// What Meta-World's policies read from its observation.
struct Observed {
  std::array<double, 3> hand{};    // obs[0:3], clipped to _HAND_SPACE
  double gripper = 0;              // obs[3]: the claws' distance apart / 0.1, clipped to [0, 1]
  std::array<double, 3> object{};  // obs[4:7]
  std::array<double, 3> goal{};    // obs[-3:]
};

// A Meta-World action: an xyz response (clipped to [-1, 1] by the step) and a grip effort.
struct Action {
  std::array<double, 3> delta{};
  double grab = 0;
};

using Strategy = Action (*)(const Observed&);
Action ReachStrategy(const Observed& o);
Action PushStrategy(const Observed& o);
Action PickPlaceStrategy(const Observed& o);

// Throws rsim::Error naming the expert when the action is not Meta-World's 4-D (a 3-D mocap delta
// and one grip DoF) or the task has no ledger.
std::unique_ptr<policies::Policy> MakeExpert(const policies::PolicyContext& context,
                                             std::string name, Strategy strategy, bool has_object);

}  // namespace rsim::embodiments::sawyer::metaworld
