#include "embodiments/sawyer/metaworld_expert.h"

#include <algorithm>
#include <cmath>

#include "core/error.h"

namespace rsim::embodiments::sawyer::metaworld {
namespace {

// SawyerXYZEnv._HAND_SPACE: the observation clips the hand position to it.
constexpr std::array<double, 3> kHandLow = {-0.525, 0.348, -0.0525};
constexpr std::array<double, 3> kHandHigh = {0.525, 1.025, 0.7};

// metaworld.policies.policy.move: p * (to - from), unclipped (the step clips).
std::array<double, 3> Move(const std::array<double, 3>& from, const std::array<double, 3>& to,
                           double p) {
  return {p * (to[0] - from[0]), p * (to[1] - from[1]), p * (to[2] - from[2])};
}

double PlanarDistance(const std::array<double, 3>& a, const std::array<double, 3>& b) {
  return std::hypot(a[0] - b[0], a[1] - b[1]);
}

class Expert : public policies::scripted::ScriptedExpert {
 public:
  Expert(const policies::PolicyContext& context, std::string name, Strategy strategy,
         bool has_object)
      : ScriptedExpert(context, std::move(name)),
        strategy_(strategy),
        hand_(Require(mjOBJ_BODY, "hand")),
        object_(has_object ? Require(mjOBJ_BODY, "obj") : -1),
        right_claw_(Require(mjOBJ_BODY, "rightclaw")),
        left_claw_(Require(mjOBJ_BODY, "leftclaw")) {
    if (!context.task.ledger) {
      throw Error(this->name() + ": the task has no ledger, so the episodes' goals are unknown");
    }
    ledger_ = LoadLedger(*context.task.ledger);
    const auto& dofs = actions().dofs();
    if (dofs.size() != 4 || dofs[0].cartesian < 0 || dofs[2].cartesian < 0 ||
        dofs[3].cartesian >= 0) {
      throw Error(this->name() + ": the action does not fit (" + std::to_string(dofs.size()) +
                  " DoFs); this expert needs Meta-World's 4-D action: metaworld_robot.yaml's "
                  "mocap delta (group 1) and grip (group 2)");
    }
  }

  void Reset(std::uint64_t seed) override {
    seed_ = seed;
    entry_ = ledger_.Find(seed);
  }

  void Act(const policies::Observation& observation, policies::ActionChunk& chunk) override {
    const mjData& data = Privileged(observation);
    // The goal is in Meta-World's observation (obs[-3:]); here it is the episode's ledger entry.
    // A seed the ledger lacks throws here, and the runner records a policy error.
    const std::array<double, 3> goal = (entry_ ? *entry_ : ledger_.ForSeed(seed_)).goal;
    Observed o;
    for (std::size_t k = 0; k < 3; ++k) {
      o.hand[k] = std::clamp(data.xpos[3 * hand_ + static_cast<int>(k)], kHandLow[k], kHandHigh[k]);
      o.object[k] = object_ >= 0 ? data.xpos[3 * object_ + static_cast<int>(k)] : 0.0;
    }
    o.goal = goal;
    double apart = 0;
    for (int k = 0; k < 3; ++k) {
      const double d = data.xpos[3 * right_claw_ + k] - data.xpos[3 * left_claw_ + k];
      apart += d * d;
    }
    o.gripper = std::clamp(std::sqrt(apart) / 0.1, 0.0, 1.0);
    const Action a = strategy_(o);
    chunk.Resize(1, 4);
    const std::span<double> row = chunk.Row(0);
    for (std::size_t k = 0; k < 3; ++k) row[k] = a.delta[k];
    row[3] = a.grab;
  }

 private:
  Strategy strategy_;
  int hand_, object_, right_claw_, left_claw_;
  Ledger ledger_;
  std::uint64_t seed_ = 0;
  const LedgerEntry* entry_ = nullptr;  // the episode's, looked up at Reset
};

}  // namespace

// SawyerReachV3Policy: toward the goal with gain 5, the gripper relaxed.
Action ReachStrategy(const Observed& o) { return {Move(o.hand, o.goal, 5.0), 0.0}; }

// SawyerPushV3Policy: above the puck (0.5 cm behind its centre along x), down onto it, then to
// the goal, gain 10; the gripper closes (0.6) once the hand is over the puck and within 10 cm of
// its height.
Action PushStrategy(const Observed& o) {
  const std::array<double, 3> puck = {o.object[0] - 0.005, o.object[1], o.object[2]};
  std::array<double, 3> desired = o.goal;
  if (PlanarDistance(o.hand, puck) > 0.02) {
    desired = {puck[0], puck[1], puck[2] + 0.2};
  } else if (std::abs(o.hand[2] - puck[2]) > 0.04) {
    desired = {puck[0], puck[1], puck[2] + 0.03};
  }
  const bool near =
      PlanarDistance(o.hand, o.object) <= 0.02 && std::abs(o.hand[2] - o.object[2]) <= 0.10;
  return {Move(o.hand, desired, 10.0), near ? 0.6 : 0.0};
}

// SawyerPickPlaceV3Policy: above the puck (10 cm), down to it while it is on the table, wait
// for the gripper to close (opening at most 0.73), then to the goal, gain 10; the gripper closes
// (1) within 7 cm of the puck.
Action PickPlaceStrategy(const Observed& o) {
  const std::array<double, 3> puck = {o.object[0] - 0.005, o.object[1], o.object[2]};
  std::array<double, 3> desired = o.goal;
  if (PlanarDistance(o.hand, puck) > 0.02) {
    desired = {puck[0], puck[1], puck[2] + 0.1};
  } else if (std::abs(o.hand[2] - puck[2]) > 0.05 && puck[2] < 0.04) {
    desired = {puck[0], puck[1], puck[2] + 0.03};
  } else if (o.gripper > 0.73) {
    desired = o.hand;
  }
  const double dx = o.hand[0] - o.object[0], dy = o.hand[1] - o.object[1],
               dz = o.hand[2] - o.object[2];
  const bool near = std::sqrt(dx * dx + dy * dy + dz * dz) < 0.07;
  return {Move(o.hand, desired, 10.0), near ? 1.0 : 0.0};
}

std::unique_ptr<policies::Policy> MakeExpert(const policies::PolicyContext& context,
                                             std::string name, Strategy strategy, bool has_object) {
  return std::make_unique<Expert>(context, std::move(name), strategy, has_object);
}

}  // namespace rsim::embodiments::sawyer::metaworld
