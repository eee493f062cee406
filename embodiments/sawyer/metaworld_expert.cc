#include "embodiments/sawyer/metaworld_expert.h"

#include <algorithm>
#include <cmath>

#include "core/error.h"

namespace rsim::embodiments::sawyer::metaworld {
namespace {

// metaworld.policies.policy.move: p * (to - from), unclipped (the step clips).
std::array<double, 3> Move(const std::array<double, 3>& from, const std::array<double, 3>& to,
                           double p) {
  return {p * (to[0] - from[0]), p * (to[1] - from[1]), p * (to[2] - from[2])};
}

double PlanarDistance(const std::array<double, 3>& a, const std::array<double, 3>& b) {
  return std::hypot(a[0] - b[0], a[1] - b[1]);
}

std::array<double, 3> Plus(const std::array<double, 3>& a, double x, double y, double z) {
  return {a[0] + x, a[1] + y, a[2] + z};
}

class Expert : public policies::scripted::ScriptedExpert {
 public:
  Expert(const policies::PolicyContext& context, std::string name, Strategy strategy, Env env)
      : ScriptedExpert(context, std::move(name)),
        strategy_(strategy),
        observer_(context.model, env) {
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
    first_ = true;
  }

  void Act(const policies::Observation& observation, policies::ActionChunk& chunk) override {
    const mjData& data = Privileged(observation);
    // The goal is in Meta-World's observation (obs[-3:]): the episode's ledger entry's. A seed
    // the ledger lacks throws here, and the runner records a policy error.
    const LedgerEntry& entry = entry_ ? *entry_ : ledger_.ForSeed(seed_);
    const Observation obs = first_ ? observer_.Begin(entry) : observer_.Next(data, entry.goal);
    first_ = false;
    const Action a = strategy_(Parse(obs));
    chunk.Resize(1, 4);
    const std::span<double> row = chunk.Row(0);
    for (std::size_t k = 0; k < 3; ++k) row[k] = a.delta[k];
    row[3] = a.grab;
  }

 private:
  Strategy strategy_;
  Observer observer_;
  Ledger ledger_;
  std::uint64_t seed_ = 0;
  const LedgerEntry* entry_ = nullptr;  // the episode's, looked up at Reset
  bool first_ = true;                   // the next call sees the reset's observation
};

}  // namespace

Observed Parse(const Observation& obs) {
  Observed o;
  for (std::size_t k = 0; k < 3; ++k) {
    o.hand[k] = obs[k];
    o.object[k] = obs[4 + k];
    o.goal[k] = obs[kObservationSize - 3 + k];
  }
  o.gripper = obs[3];
  return o;
}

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

// SawyerDoorOpenV3Policy: to 5 cm short of the handle along x, first 20 cm above and 6 cm
// aside, then down beside it, then onto it (which swings the door); gain 25, gripper closed.
Action DoorOpenStrategy(const Observed& o) {
  const std::array<double, 3> door = Plus(o.object, -0.05, 0, 0);
  std::array<double, 3> desired = door;
  if (PlanarDistance(o.hand, door) > 0.12) {
    desired = Plus(door, 0.06, 0.02, 0.2);
  } else if (std::abs(o.hand[2] - door[2]) > 0.04) {
    desired = Plus(door, 0.06, 0.02, 0);
  }
  return {Move(o.hand, desired, 25.0), 1.0};
}

// SawyerDrawerOpenV3Policy: 30 cm above the handle point (2 cm under it), down to it, gain 4;
// then pull 6 cm toward the robot with gain 50; the gripper open.
Action DrawerOpenStrategy(const Observed& o) {
  const std::array<double, 3> drawer = Plus(o.object, 0, 0, -0.02);
  if (PlanarDistance(o.hand, drawer) > 0.06) {
    return {Move(o.hand, Plus(drawer, 0, 0, 0.3), 4.0), -1.0};
  }
  if (std::abs(o.hand[2] - drawer[2]) > 0.04) return {Move(o.hand, drawer, 4.0), -1.0};
  return {Move(o.hand, Plus(drawer, 0, -0.06, 0), 50.0), -1.0};
}

// SawyerDrawerCloseV3Policy: from the robot's side of the drawer, up (to 50 cm above the handle
// point) and over to 7.5 cm in front of it at 23 cm, down, then push it shut; gain 25, gripper
// closed.
Action DrawerCloseStrategy(const Observed& o) {
  const std::array<double, 3> drawer = Plus(o.object, 0, 0, -0.02);
  std::array<double, 3> desired = drawer;
  if (o.hand[1] > drawer[1]) {
    desired = o.hand[2] < drawer[2] + 0.23
                  ? std::array<double, 3>{o.hand[0], o.hand[1], drawer[2] + 0.5}
                  : Plus(drawer, 0, -0.075, 0.23);
  } else if (std::abs(o.hand[2] - drawer[2]) > 0.04) {
    desired = Plus(drawer, 0, -0.075, 0);
  }
  return {Move(o.hand, desired, 25.0), 1.0};
}

// SawyerButtonPressTopdownV3Policy: 10 cm above the button, then down onto it; gain 25, gripper
// closed.
Action ButtonPressTopdownStrategy(const Observed& o) {
  const std::array<double, 3> desired =
      PlanarDistance(o.hand, o.object) > 0.04 ? Plus(o.object, 0, 0, 0.1) : o.object;
  return {Move(o.hand, desired, 25.0), 1.0};
}

// SawyerPegInsertionSideV3Policy: 30 cm above the peg, down to it, then (gripping, 0.6) to
// 40 cm in front of the hole (x -0.35, the goal's y, z 0.16), then into it; gain 25. The
// gripper is open (-1) until the hand is over the peg and within 15 cm of its height.
Action PegInsertSideStrategy(const Observed& o) {
  const std::array<double, 3> hole = {-0.35, o.goal[1], 0.16};
  std::array<double, 3> desired = hole;
  if (PlanarDistance(o.hand, o.object) > 0.04) {
    desired = Plus(o.object, 0, 0, 0.3);
  } else if (std::abs(o.hand[2] - o.object[2]) > 0.025) {
    desired = o.object;
  } else if (std::hypot(o.object[1] - hole[1], o.object[2] - hole[2]) > 0.03) {
    desired = Plus(hole, 0.4, 0, 0);
  }
  const bool apart =
      PlanarDistance(o.hand, o.object) > 0.04 || std::abs(o.hand[2] - o.object[2]) > 0.15;
  return {Move(o.hand, desired, 25.0), apart ? -1.0 : 0.6};
}

namespace {
// The window policies: from `above` over a point offset from the handle (`aside` along x, 3 cm
// behind, 8 cm under), down to it, then `slide` along x; gain 25, gripper closed.
Action SlideWindow(const Observed& o, double aside, double above, double slide) {
  const std::array<double, 3> window = Plus(o.object, aside, -0.03, -0.08);
  std::array<double, 3> desired = Plus(window, slide, 0, 0);
  if (PlanarDistance(o.hand, window) > 0.04) {
    desired = Plus(window, 0, 0, above);
  } else if (std::abs(o.hand[2] - window[2]) > 0.02) {
    desired = window;
  }
  return {Move(o.hand, desired, 25.0), 1.0};
}
}  // namespace

// SawyerWindowOpenV3Policy: 3 cm to -x of the handle, from 30 cm above; then 10 cm along +x.
Action WindowOpenStrategy(const Observed& o) { return SlideWindow(o, -0.03, 0.3, 0.1); }

// SawyerWindowCloseV3Policy: 3 cm to +x of the handle, from 25 cm above; then 10 cm along -x.
Action WindowCloseStrategy(const Observed& o) { return SlideWindow(o, 0.03, 0.25, -0.1); }

std::unique_ptr<policies::Policy> MakeExpert(const policies::PolicyContext& context,
                                             std::string name, Strategy strategy, Env env) {
  return std::make_unique<Expert>(context, std::move(name), strategy, env);
}

}  // namespace rsim::embodiments::sawyer::metaworld
