#include <string>
#include <vector>

#include "manifest/error.h"
#include "manifest/field_reader.h"
#include "policies/baselines.h"
#include "policies/fault_policies.h"
#include "policies/onnx_policy.h"
#include "policies/policy.h"
#include "policies/scripted/aloha_experts.h"
#include "policies/scripted/franka_panda_expert.h"
#include "policies/scripted/google_robot_expert.h"
#include "policies/scripted/pusht_expert.h"
#include "policies/scripted/sawyer_expert.h"
#include "policies/scripted/so100_follower_expert.h"
#include "policies/scripted/ur_expert.h"
#include "policies/scripted/widowx_expert.h"

namespace rsim::policies {
namespace {

constexpr std::string_view kScripted = "scripted";

bool Serves(const PolicyEntry& entry, std::string_view task) {
  return entry.task.empty() || entry.task == task;
}

}  // namespace

// To add a policy: write it under policies/, then add ONE line below (sorted by name).
const std::vector<PolicyEntry>& BuiltinPolicies() {
  static const std::vector<PolicyEntry> kPolicies = {
      {"hang", "fault injection: a call that never returns (for the watchdog)", "",
       &CreateHangPolicy},
      {"hold", "hold the reset pose (first observed state)", "", &CreateHoldPolicy},
      {"nan", "fault injection: NaN actions (recorded as action_invalid)", "", &CreateNanPolicy},
      {"onnx", "the skill's own ONNX export, on rsim's executor (runtime: onnx)", "",
       &CreateOnnxPolicy},
      {"onnx_diffusion", "the skill's own ONNX denoiser + encoder, sampled by rsim (DDPM/DDIM)", "",
       &CreateDiffusionPolicy},
      {"random", "uniform in each DoF's ctrlrange, seeded per episode", "", &CreateRandomPolicy},
      {"scripted_insertion", "privileged IK expert: peg into socket", "insertion",
       &scripted::CreateInsertionExpert},
      {"scripted_pick_can", "privileged IK expert: lift the coke can", "pick_can",
       &scripted::CreatePickCanExpert},
      {"scripted_pick_lift", "privileged IK expert: lift the cube (SO-100)", "pick_lift",
       &scripted::CreateSo100PickLiftExpert},
      {"scripted_pick_place", "privileged IK expert: cube into the basket", "pick_place",
       &scripted::CreateFrankaPickPlaceExpert},
      {"scripted_push", "privileged IK expert: puck onto the goal (Sawyer)", "push",
       &scripted::CreateSawyerPushExpert},
      {"scripted_push_t", "privileged push planner on the simulator: T onto the goal", "push_t",
       &scripted::CreatePushTExpert},
      {"scripted_push_to_target", "privileged IK expert: push the block (UR arms)",
       "push_to_target", &scripted::CreatePushToTargetExpert},
      {"scripted_put_on_towel", "privileged IK expert: spoon onto the towel (WidowX)",
       "put_on_towel", &scripted::CreateWidowxPutOnTowelExpert},
      {"scripted_transfer_cube", "privileged IK expert: cube hand-over", "transfer_cube",
       &scripted::CreateTransferCubeExpert},
      {"scripted_weakened", "fault injection: the task's expert, frozen in ~25% of episodes", "",
       &CreateWeakenedExpert},
      {"slow", "fault injection: holds, but sleeps RSIM_FAULT_SLOW_MS (25) ms per call", "",
       &CreateSlowPolicy},
      {"zero", "the all-zero action", "", &CreateZeroPolicy},
  };
  return kPolicies;
}

const PolicyEntry& FindPolicy(std::string_view name, std::string_view task) {
  std::vector<std::string> names;
  const PolicyEntry* other_task = nullptr;
  bool has_expert = false;
  for (const PolicyEntry& entry : BuiltinPolicies()) {
    const bool serves = Serves(entry, task);
    const bool expert = !entry.task.empty() && entry.name.starts_with(kScripted);
    if (serves && (entry.name == name || (name == kScripted && expert))) return entry;
    if (entry.name == name) other_task = &entry;
    if (serves) {
      names.emplace_back(entry.name);
      has_expert = has_expert || expert;
    }
  }
  if (has_expert) names.emplace_back(kScripted);
  Diagnostic d;
  d.file = "--policy";
  if (other_task != nullptr) {
    d.what = "policy '" + std::string(name) + "' serves task '" + std::string(other_task->task) +
             "', not '" + std::string(task) + "'";
  } else if (name == kScripted) {
    d.what = "no scripted expert for task '" + std::string(task) + "'";
  } else {
    d.what = "no policy '" + std::string(name) + "' for task '" + std::string(task) + "'";
  }
  d.expected = "one of " + manifest::JoinChoices(names);
  if (other_task == nullptr) {
    if (std::string near = manifest::ClosestMatch(name, names); !near.empty()) {
      d.hint = "did you mean '" + near + "'?";
    }
  }
  throw InputError({d});
}

}  // namespace rsim::policies
