#include <string>
#include <vector>

#include "policies/baselines.h"
#include "policies/fault_policies.h"
#include "policies/onnx_policy.h"
#include "policies/policy.h"
#include "policies/remote_policy.h"

namespace rsim::policies {

// To add a policy that serves any task: write it under policies/, then add ONE line below
// (sorted by name). A task's scripted expert is registered with its embodiment instead.
const std::vector<PolicyEntry>& BuiltinPolicies() {
  static const std::vector<PolicyEntry> kPolicies = {
      {"hang", "fault injection: a call that never returns (for the watchdog)", &CreateHangPolicy},
      {"hold", "hold the reset pose (first observed state)", &CreateHoldPolicy},
      {"nan", "fault injection: NaN actions (recorded as action_invalid)", &CreateNanPolicy},
      {"onnx", "the skill's own ONNX export, on rsim's executor (runtime: onnx)",
       &CreateOnnxPolicy},
      {"onnx_diffusion", "the skill's own ONNX denoiser + encoder, sampled by rsim (DDPM/DDIM)",
       &CreateDiffusionPolicy},
      {"random", "uniform in each DoF's ctrlrange, seeded per episode", &CreateRandomPolicy},
      {"remote", "a policy served over openpi's WebSocket protocol: --policy ws://HOST:PORT",
       &CreateRemotePolicy},
      {"scripted_weakened", "fault injection: the task's expert, frozen in ~25% of episodes",
       &CreateWeakenedExpert},
      {"slow", "fault injection: holds, but sleeps RSIM_FAULT_SLOW_MS (25) ms per call",
       &CreateSlowPolicy},
      {"zero", "the all-zero action", &CreateZeroPolicy},
  };
  return kPolicies;
}

const PolicyEntry* FindBuiltinPolicy(std::string_view name) {
  for (const PolicyEntry& entry : BuiltinPolicies()) {
    if (entry.name == name) return &entry;
  }
  return nullptr;
}

}  // namespace rsim::policies
