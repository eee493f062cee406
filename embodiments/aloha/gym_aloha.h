#pragma once

// gym-aloha 0.1.5's own episodes, reproduced step for step on its unmodified scenes (unpacked under
// .deps/ by scripts/fetch_gym_aloha.sh): its reset (the object poses of utils.sample_box_pose and
// sample_insertion_pose, START_ARM_POSE, dm_control's reset), dm_control's legacy control step and
// its reward stages. tests/embodiments/gym_aloha_parity_test.cc holds them against episodes that
// gym-aloha itself wrote (scripts/peers/make_gym_aloha_parity.py).

#include <array>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include <mujoco/mujoco.h>

#include "sim/task.h"

namespace rsim::embodiments::aloha::gym_aloha {

// gym_aloha.constants.START_ARM_POSE: per arm six joints and the two fingers.
inline constexpr std::array<double, 16> kStartArmPose = {
    0, -0.96, 1.16, 0, -0.3, 0, 0.02239, -0.02239, 0, -0.96, 1.16, 0, -0.3, 0, 0.02239, -0.02239};

enum class Task { kTransferCube, kInsertion };

// The objects' free-joint qpos gym-aloha writes after the arms for `seed`: sample_box_pose (the
// cube's x, y, z from np.random.RandomState(seed).uniform, quaternion 1 0 0 0), or
// sample_insertion_pose (the peg's, then the socket's, from one generator).
std::vector<double> ObjectQpos(Task task, std::uint32_t seed);

// dm_control's reset as gym-aloha's tasks run it: mj_resetData, START_ARM_POSE into qpos[:16] and
// ctrl[:16], `object_qpos` into the last qpos, then mj_forward with actuation disabled. `model` is
// only read, so workers may share it. Throws rsim::Error when the model does not have gym-aloha's
// sizes for `object_qpos`.
void Reset(const mjModel& model, mjData& data, std::span<const double> object_qpos);

// One control step once ctrl is set: dm_control's legacy step, mj_step2, mj_step x (substeps - 1),
// mj_step1, so contacts and poses are current when the reward and the cameras read them.
void LegacyStep(const mjModel& model, mjData& data, int substeps);

// gym-aloha's get_reward: stages 0-4 from the contacts, each pair matched as gym-aloha lists it,
// (geom1, geom2) in that order. Built once per model; throws rsim::Error naming a missing geom.
class Reward {
 public:
  Reward(const mjModel& model, Task task);
  int operator()(const mjData& data) const;
  static constexpr int kMax = 4;

 private:
  bool Touching(const mjData& data, std::span<const int> first, int second) const;
  Task task_;
  std::vector<int> object_;   // red_box, or red_peg
  std::vector<int> sockets_;  // socket-1 ... socket-4
  int left_finger_ = -1, right_finger_ = -1, table_ = -1, pin_ = -1;
};

// A gym-aloha task as rsim's runner runs it (the registered tasks transfer_cube_gym_aloha and
// insertion_gym_aloha): its reset for the episode's seed, dm_control's legacy step, its reward,
// and the object pose each reset drew. Throws rsim::Error when built on a scene without
// gym-aloha's sizes, geoms or 0.02 s control step; Reset throws for a seed NumPy's RandomState
// does not take (it needs 0 <= seed < 2^32).
class ReferenceTask : public sim::Task {
 public:
  ReferenceTask(const sim::TaskSpec& spec, const mjModel& model, gym_aloha::Task task);
  void Reset(const mjModel& model, mjData& data, std::uint64_t seed) const override;
  void Step(const mjModel& model, mjData& data, int substeps) const override {
    LegacyStep(model, data, substeps);
  }
  double Reward(const mjModel&, const mjData& data) const override { return reward_(data); }
  double max_reward() const override { return gym_aloha::Reward::kMax; }
  // {"object_qpos": [...]}: the objects' free-joint qpos for `seed`, at full precision.
  nlohmann::json ResetDraws(std::uint64_t seed) const override;

 private:
  gym_aloha::Task task_;
  gym_aloha::Reward reward_;
  std::string file_;
};

}  // namespace rsim::embodiments::aloha::gym_aloha
