#pragma once

// Policies that misbehave on purpose, for testing the harness: the runner, the gate and the
// outcome bookkeeping must survive them.

#include <memory>

#include "policies/policy.h"

namespace rsim::policies {

// `nan`: every action is NaN (the runner must record action_invalid and apply nothing).
std::unique_ptr<Policy> CreateNanPolicy(const PolicyContext& context);

// `scripted_weakened`: the task's scripted expert, except that in about a quarter of the
// episodes (chosen from the episode seed alone) it freezes at step 60 and holds that state: an
// injected regression of about 25 points of success for the gate's tests.
std::unique_ptr<Policy> CreateWeakenedExpert(const PolicyContext& context);

}  // namespace rsim::policies
