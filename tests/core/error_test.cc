#include "core/error.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/strings.h"

namespace rsim {
namespace {

using ::testing::HasSubstr;

TEST(UnknownChoiceTest, NamesTheValueTheChoicesAndANearMiss) {
  const Diagnostic d = UnknownChoice("--task", "no task 'pick_plac' for embodiment 'franka_panda'",
                                     "pick_plac", {"pick_place", "stack"});
  EXPECT_EQ(d.Format(),
            "--task: error: no task 'pick_plac' for embodiment 'franka_panda'; got 'pick_plac'; "
            "expected one of pick_place or stack; did you mean 'pick_place'?");
}

TEST(UnknownChoiceTest, NoHintForAFarValueAndTheFallbackForNoChoices) {
  EXPECT_EQ(UnknownChoice("--suite", "no suite 'xyz'", "xyz", {"rsim_pusht"}).hint, "");
  EXPECT_EQ(UnknownChoice("--policy", "no policy 'a'", "a", {}, "a registered policy").expected,
            "a registered policy");
  try {
    ThrowUnknownChoice("--skill", "no skill 'act-alhoa'", "act-alhoa", {"act-aloha"});
    FAIL() << "no exception";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("did you mean 'act-aloha'?"));
  }
}

TEST(StringsTest, ClosestMatchToleratesCaseAndSmallTypos) {
  EXPECT_EQ(ClosestMatch("MIT", {"mit", "apache-2.0"}), "mit");
  EXPECT_EQ(ClosestMatch("alhoa", {"aloha", "pusht"}), "aloha");  // a transposition
  EXPECT_EQ(ClosestMatch("ur3", {"ur5e", "ur10e"}), "");
  EXPECT_EQ(JoinChoices({"a", "b", "c"}), "a, b or c");
  EXPECT_EQ(JoinChoices({"a"}), "a");
}

}  // namespace
}  // namespace rsim
