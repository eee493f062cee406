#pragma once

// Policies that misbehave on purpose, for testing the harness: the runner, the gate and the
// outcome bookkeeping must survive them.

#include <memory>

#include "policies/policy.h"

namespace rsim::policies {

// `nan`: every action is NaN (the runner must record action_invalid and apply nothing).
std::unique_ptr<Policy> CreateNanPolicy(const PolicyContext& context);

// `slow`: holds the first observed state (like `hold`) but sleeps before every answer, past any
// budget the harness is tested with: RSIM_FAULT_SLOW_MS milliseconds (default 25, i.e. 5 x the
// 5 ms budget of rsim's scripted skills: every call is a budget violation, none a timeout).
// Throws rsim::Error at creation on a malformed RSIM_FAULT_SLOW_MS.
std::unique_ptr<Policy> CreateSlowPolicy(const PolicyContext& context);

// `hang`: a call that never returns (blocks its thread forever), for the watchdog. Without
// settings it hangs on the first call of every episode. RSIM_FAULT_HANG_SEED=S limits that to
// the episode of seed S; RSIM_FAULT_HANG_MARKER=FILE to the first such episode across processes
// (it hangs only if it can create FILE, which must not exist), so that a resumed run finishes.
// Episodes it does not hang in hold the first observed state. Throws rsim::Error at creation on
// a malformed RSIM_FAULT_HANG_SEED.
std::unique_ptr<Policy> CreateHangPolicy(const PolicyContext& context);

// `scripted_weakened`: the task's scripted expert, except that in about a quarter of the
// episodes (chosen from the episode seed alone) it freezes at step 60 and holds that state: an
// injected regression of about 25 points of success for the gate's tests.
std::unique_ptr<Policy> CreateWeakenedExpert(const PolicyContext& context);

}  // namespace rsim::policies
