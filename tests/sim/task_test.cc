// Tasks resolve every name they need when they are built, so a scene that lacks one fails before
// any episode, with the task file's line and the names the scene does define.

#include "sim/task.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

#include "manifest/error.h"
#include "sim/scene.h"
#include "tests/temp_path.h"

namespace rsim::sim {
namespace {

namespace fs = std::filesystem;
using ::testing::AllOf;
using ::testing::HasSubstr;

std::string BuildError(const TaskSpec& spec, const mjModel& model) {
  try {
    FindTask(spec.embodiment, spec.name).create(spec, model);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(TaskTest, AMissingKeyframeFailsWhenTheTaskIsBuiltAtTheTaskFilesLine) {
  // A copy of the ALOHA embodiment whose task.yaml names a keyframe its scene lacks.
  const fs::path root = testing::UniqueTempPath("rsim_task_keyframe");
  fs::create_directories(root);
  fs::copy(fs::path(RSIM_SOURCE_DIR) / "scenes" / "aloha", root / "aloha",
           fs::copy_options::recursive);
  const fs::path task_yaml = root / "aloha" / "transfer_cube" / "task.yaml";
  std::stringstream text;
  text << std::ifstream(task_yaml).rdbuf();
  const std::string edited =
      std::regex_replace(text.str(), std::regex(R"(keyframe: *\S+)"), "keyframe: homee");
  ASSERT_NE(edited, text.str());
  std::ofstream(task_yaml) << edited;
  int line = 0;
  std::istringstream lines(edited);
  for (std::string l; std::getline(lines, l);) {
    ++line;
    if (l.rfind("keyframe:", 0) == 0) break;
  }

  const TaskSpec spec = LoadTaskSpec(task_yaml);
  const ModelPtr model = LoadModel(spec.scene_xml);
  EXPECT_THAT(BuildError(spec, *model),
              AllOf(HasSubstr(task_yaml.string() + ":" + std::to_string(line) + ":11: error: "),
                    HasSubstr("keyframe: task 'transfer_cube' resets to a keyframe that"),
                    HasSubstr("got 'homee'"), HasSubstr("expected one of home;"),
                    HasSubstr("did you mean 'home'?")));
  fs::remove_all(root);
}

// Every registered task checks its keyframe at build time, not at its first reset.
TEST(TaskTest, EveryTaskChecksItsKeyframeWhenBuilt) {
  for (const TaskEntry& entry : BuiltinTasks()) {
    const fs::path file = fs::path(RSIM_SOURCE_DIR) / "scenes" / std::string(entry.embodiment) /
                          std::string(entry.name) / "task.yaml";
    TaskSpec spec = LoadTaskSpec(file);
    const ModelPtr model = LoadModel(spec.scene_xml);
    EXPECT_EQ(BuildError(spec, *model), "") << entry.embodiment << "/" << entry.name;
    spec.keyframe = "no_such_keyframe";
    EXPECT_THAT(BuildError(spec, *model), HasSubstr("got 'no_such_keyframe'"))
        << entry.embodiment << "/" << entry.name;
  }
}

}  // namespace
}  // namespace rsim::sim
