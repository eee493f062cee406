// The embodiment registry (embodiments/registry.h), generated from the folders: sorted and
// unique, lookups keyed by (embodiment, task), and policy names resolved per task with errors
// that list what serves it.

#include "embodiments/registry.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>

#include "core/error.h"

namespace rsim::embodiments {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;

std::string ErrorOf(const std::function<void()>& fn) {
  try {
    fn();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(RegistryTest, OneEntryPerFolderSortedAndUnique) {
  const Registry& r = Builtin();
  ASSERT_FALSE(r.embodiments().empty());
  std::vector<std::string> folders;
  for (const auto& entry : std::filesystem::directory_iterator(
           std::filesystem::path(RSIM_SOURCE_DIR) / "embodiments")) {
    if (std::filesystem::is_regular_file(entry.path() / "robot.yaml")) {
      folders.push_back(entry.path().filename().string());
    }
  }
  std::sort(folders.begin(), folders.end());
  EXPECT_EQ(r.names(), folders) << "the table is generated from the folders";
  for (const Embodiment& e : r.embodiments()) {
    ASSERT_FALSE(e.tasks.empty()) << e.name;
    for (std::size_t i = 1; i < e.tasks.size(); ++i)
      EXPECT_LT(e.tasks[i - 1].name, e.tasks[i].name);
  }
}

TEST(RegistryTest, TasksAreKeyedByEmbodimentAndTask) {
  EXPECT_EQ(Builtin().FindTask("ur5e", "push_to_target").expert.name, "scripted_push_to_target");
  EXPECT_EQ(Builtin().FindTask("sawyer", "push").expert.name, "scripted_push");
  // Another embodiment's task name is not this one's.
  EXPECT_THAT(ErrorOf([] { Builtin().FindTask("ur5e", "push"); }),
              AllOf(HasSubstr("--task: error: no task 'push' for embodiment 'ur5e'"),
                    HasSubstr("expected one of push_to_target")));
  EXPECT_THAT(ErrorOf([] { Builtin().Find("alhoa"); }),
              AllOf(HasSubstr("no embodiment 'alhoa'"), HasSubstr("did you mean 'aloha'?")));
}

TEST(RegistryTest, ScriptedIsTheTasksExpertAndBaselinesServeEveryTask) {
  const Registry& r = Builtin();
  EXPECT_EQ(r.FindPolicy("scripted", "aloha", "transfer_cube").name, "scripted_transfer_cube");
  EXPECT_EQ(r.FindPolicy("scripted_insertion", "aloha", "insertion").name, "scripted_insertion");
  EXPECT_EQ(r.FindPolicy("hold", "widowx", "put_on_towel").name, "hold");
  EXPECT_EQ(r.FindPolicy("random", "pusht", "push_t").name, "random");
}

TEST(RegistryTest, AnUnknownPolicyListsThoseServingTheTask) {
  const std::string what =
      ErrorOf([] { Builtin().FindPolicy("scriptd_transfer_cube", "aloha", "transfer_cube"); });
  EXPECT_THAT(what, HasSubstr("no policy 'scriptd_transfer_cube' for task 'transfer_cube'"));
  for (const char* name : {"hold", "random", "zero", "scripted_transfer_cube", "scripted"}) {
    EXPECT_THAT(what, HasSubstr(name));
  }
  EXPECT_THAT(what, Not(HasSubstr("scripted_insertion")));
  EXPECT_THAT(what, HasSubstr("did you mean 'scripted_transfer_cube'?"));
}

TEST(RegistryTest, AnExpertOfAnotherTaskIsRefusedNamingItsTask) {
  EXPECT_THAT(ErrorOf([] { Builtin().FindPolicy("scripted_insertion", "aloha", "transfer_cube"); }),
              HasSubstr("serves task 'insertion' of aloha, not 'transfer_cube'"));
  EXPECT_THAT(ErrorOf([] { Builtin().FindPolicy("scripted", "aloha", "no_such_task"); }),
              HasSubstr("no task 'no_such_task' for embodiment 'aloha'"));
}

}  // namespace
}  // namespace rsim::embodiments
