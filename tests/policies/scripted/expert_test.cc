// The scripted-expert skeleton (policies/scripted/expert.h) against ALOHA's action: arms bound by
// prefix and by name, errors that name the expert and what it found, the privileged-state check,
// and an action row that holds what the expert does not drive.

#include "policies/scripted/expert.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/error.h"
#include "tests/task_fixture.h"

namespace rsim::policies::scripted {
namespace {

using ::testing::HasSubstr;

// A minimal expert: drives the left arm to its current pose, nothing else.
class LeftArmOnly : public ScriptedExpert {
 public:
  LeftArmOnly(const PolicyContext& context, const ArmJoints& joints)
      : ScriptedExpert(context, "test_expert"),
        arm_(BindArm("left/gripper_site", joints, "ALOHA's left arm")) {}
  void Reset(std::uint64_t) override {}
  void Act(const Observation& observation, ActionChunk& chunk) override {
    const mjData& data = Privileged(observation);
    arm_.LoadJoints(data);
    const std::span<double> row = StartRow(observation, chunk);
    std::vector<double> q = arm_.q;
    for (double& v : q) v += 0.1;
    WriteArm(arm_, q, row);
  }
  const ExpertArm& arm() const { return arm_; }

 private:
  ExpertArm arm_;
};

TEST(ScriptedExpertTest, BindsAnArmByPrefixOrByNameInIkOrder) {
  const testing::TaskFixture f("aloha", "transfer_cube");
  const LeftArmOnly by_prefix(f.context(), {.prefix = "left/", .gripper = true});
  EXPECT_EQ(by_prefix.arm().dofs.size(), 6u);
  ASSERT_TRUE(by_prefix.arm().gripper.has_value());
  EXPECT_EQ(f.actions.dofs()[*by_prefix.arm().gripper].joint, "left/gripper");
  const LeftArmOnly by_name(f.context(), {.names = {"left/wrist_rotate", "left/waist"}});
  ASSERT_EQ(by_name.arm().action_index.size(), 2u);
  EXPECT_EQ(f.actions.dofs()[by_name.arm().action_index[0]].joint, "left/wrist_rotate");
  EXPECT_FALSE(by_name.arm().gripper.has_value());
}

TEST(ScriptedExpertTest, AnActionThatDoesNotFitIsRefusedNamingWhatWasFound) {
  const testing::TaskFixture f("aloha", "transfer_cube");
  try {
    LeftArmOnly(f.context(), {.prefix = "left/", .count = 7});
    FAIL() << "accepted 6 arm DoFs as 7";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("test_expert: the action does not fit (found 6 arm DoFs "
                                    "under 'left/'); this expert needs ALOHA's left arm"));
  }
  try {
    LeftArmOnly(f.context(), {.names = {"left/elbow", "left/no_such_joint"}});
    FAIL() << "accepted an unknown joint";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("test_expert: the action map has no DoF for joint "
                                    "'left/no_such_joint'"));
  }
}

TEST(ScriptedExpertTest, ActsOnlyWithThePrivilegedStateAndHoldsWhatItDoesNotDrive) {
  const testing::TaskFixture f("aloha", "transfer_cube");
  LeftArmOnly expert(f.context(), {.prefix = "left/", .gripper = true});
  const sim::DataPtr data = f.Reset(3);
  std::vector<double> state(f.actions.dim());
  f.actions.ReadState(*data, state);
  ActionChunk chunk;
  try {
    expert.Act(Observation{0, state, {}, nullptr}, chunk);
    FAIL() << "acted without the simulator state";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("test_expert: needs the simulator state"));
  }
  expert.Act(Observation{0, state, {}, data.get()}, chunk);
  ASSERT_EQ(chunk.rows, 1);
  for (std::size_t i = 0; i < state.size(); ++i) {
    const bool driven =
        std::count(expert.arm().action_index.begin(), expert.arm().action_index.end(), i) > 0;
    if (driven) {
      EXPECT_NE(chunk.Row(0)[i], state[i]) << f.actions.dofs()[i].joint;
    } else {
      EXPECT_EQ(chunk.Row(0)[i], state[i]) << f.actions.dofs()[i].joint;
    }
  }
}

}  // namespace
}  // namespace rsim::policies::scripted
