#pragma once

// rsim's experts for Meta-World's tasks: the strategies of Meta-World's own scripted policies
// (metaworld/policies/sawyer_*_v3_policy.py: their waypoints, gains and grip efforts), written for
// rsim. They read Meta-World's 39-D observation (metaworld::Observer), whose goal is the
// episode's ledger entry's, as Meta-World's policies read theirs.

#include <array>
#include <memory>

#include "embodiments/sawyer/metaworld.h"
#include "policies/scripted/expert.h"

namespace rsim::embodiments::sawyer::metaworld {

// What Meta-World's policies read from its observation (their _parse_obs).
struct Observed {
  std::array<double, 3> hand{};    // obs[0:3], clipped to _HAND_SPACE
  double gripper = 0;              // obs[3]: the claws' distance apart / 0.1, clipped to [0, 1]
  std::array<double, 3> object{};  // obs[4:7]: the environment's object (handle, button, peg...)
  std::array<double, 3> goal{};    // obs[-3:]
};
Observed Parse(const Observation& obs);

// A Meta-World action: an xyz response (clipped to [-1, 1] by the step) and a grip effort.
struct Action {
  std::array<double, 3> delta{};
  double grab = 0;
};

using Strategy = Action (*)(const Observed&);
Action ReachStrategy(const Observed& o);
Action PushStrategy(const Observed& o);
Action PickPlaceStrategy(const Observed& o);
Action DoorOpenStrategy(const Observed& o);
Action DrawerOpenStrategy(const Observed& o);
Action DrawerCloseStrategy(const Observed& o);
Action ButtonPressTopdownStrategy(const Observed& o);
Action PegInsertSideStrategy(const Observed& o);
Action WindowOpenStrategy(const Observed& o);
Action WindowCloseStrategy(const Observed& o);

// Throws rsim::Error naming the expert when the action is not Meta-World's 4-D (a 3-D mocap delta
// and one grip DoF), the task has no ledger, or the scene lacks what `env` observes.
std::unique_ptr<policies::Policy> MakeExpert(const policies::PolicyContext& context,
                                             std::string name, Strategy strategy, Env env);

}  // namespace rsim::embodiments::sawyer::metaworld
