// Every registered task, with nothing written for it by hand: its folder is complete, its scene
// loads, its robot file describes the scene, it holds still for one second of physics with the
// reset's controls and renders every camera; it resolves its keyframe when built; its reset
// depends on the seed alone. A new embodiment is covered by being registered.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

#include "core/error.h"
#include "embodiments/registry.h"
#include "manifest/compatibility.h"
#include "manifest/robot_description.h"
#include "sim/egl_context.h"
#include "sim/renderer.h"
#include "sim/scene.h"
#include "sim/task.h"
#include "tests/temp_path.h"

namespace rsim::embodiments {
namespace {

namespace fs = std::filesystem;
using ::testing::AllOf;
using ::testing::HasSubstr;

struct TaskName {
  std::string embodiment, task;
};

std::vector<TaskName> Registered() {
  std::vector<TaskName> all;
  for (const Embodiment& e : Builtin().embodiments()) {
    for (const TaskRegistration& t : e.tasks)
      all.push_back({std::string(e.name), std::string(t.name)});
  }
  return all;
}

fs::path TaskFile(const TaskName& t) {
  return fs::path(RSIM_SOURCE_DIR) / "embodiments" / t.embodiment / t.task / "task.yaml";
}

const TaskRegistration& Registration(const TaskName& t) {
  return Builtin().FindTask(t.embodiment, t.task);
}

std::string BuildError(const sim::TaskSpec& spec, const mjModel& model, const TaskName& t) {
  try {
    Registration(t).create(spec, model);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

// Seeds every task takes: a ledger task (Meta-World's) knows only its suite's, 1000 + i.
class TaskTest : public ::testing::TestWithParam<TaskName> {};

TEST_P(TaskTest, ItsFolderNamesItAndItsExpert) {
  const sim::TaskSpec spec = sim::LoadTaskSpec(TaskFile(GetParam()));
  EXPECT_EQ(spec.embodiment, GetParam().embodiment);
  EXPECT_EQ(spec.name, GetParam().task);
  EXPECT_TRUE(fs::is_regular_file(fs::path(RSIM_SOURCE_DIR) / "embodiments" /
                                  GetParam().embodiment / "NOTES.md"));
  EXPECT_THAT(std::string(Registration(GetParam()).expert.name),
              ::testing::StartsWith("scripted_"));
}

TEST_P(TaskTest, SceneLoadsHoldsStillAndRendersEveryCamera) {
  const sim::TaskSpec spec = sim::LoadTaskSpec(TaskFile(GetParam()));
  const sim::ModelPtr model = sim::LoadTaskModel(spec, {});
  const manifest::LoadedRobot robot = manifest::LoadRobot(spec.robot_file);
  for (const auto& check : manifest::VerifyRobotAgainstScene(
           robot.robot, sim::ExtractSurface(*model, spec.scene_xml.string()))) {
    EXPECT_TRUE(check.passed) << check.what << "; expected " << check.expected << "; found "
                              << check.found;
  }
  const auto task = Registration(GetParam()).create(spec, *model);
  sim::DataPtr data(mj_makeData(model.get()));
  task->ResetModel(*model, /*seed=*/1000);  // this test's own model
  task->Reset(*model, *data, /*seed=*/1000);
  const int steps = static_cast<int>(std::round(1.0 / model->opt.timestep));
  for (int i = 0; i < steps; ++i) mj_step(model.get(), data.get());
  for (int w = 0; w < mjNWARNING; ++w) {
    EXPECT_EQ(data->warning[w].number, 0) << "MuJoCo warning " << w << " after one second";
  }
  for (int i = 0; i < model->nq; ++i) ASSERT_TRUE(std::isfinite(data->qpos[i]));

  auto context = sim::EglContext::Create(sim::RendererChoice::kAuto);
  for (const auto& camera : robot.robot.cameras) {
    const int id = mj_name2id(model.get(), mjOBJ_CAMERA, camera.mjcf_name().c_str());
    ASSERT_GE(id, 0) << camera.name;
    sim::Renderer renderer(*model, {.width = static_cast<int>(camera.width),
                                    .height = static_cast<int>(camera.height)});
    std::vector<std::uint8_t> rgb(renderer.frame_bytes());
    renderer.Render(*data, id, rgb);
    EXPECT_FALSE(sim::AnalyzeFrame(rgb).constant)
        << "camera " << camera.name << " renders a constant image";
  }
}

TEST_P(TaskTest, ChecksItsKeyframeWhenBuilt) {
  sim::TaskSpec spec = sim::LoadTaskSpec(TaskFile(GetParam()));
  const sim::ModelPtr model = sim::LoadTaskModel(spec, {});
  EXPECT_EQ(BuildError(spec, *model, GetParam()), "");
  if (spec.keyframe.empty()) {
    // Only a reference task resets without one: it writes the whole state as its reference does.
    EXPECT_TRUE(spec.reference_scene.has_value()) << TaskFile(GetParam()) << " names no keyframe";
    return;
  }
  spec.keyframe = "no_such_keyframe";
  EXPECT_THAT(BuildError(spec, *model, GetParam()), HasSubstr("got 'no_such_keyframe'"));
}

TEST_P(TaskTest, ResetDependsOnTheSeedAlone) {
  const sim::TaskSpec spec = sim::LoadTaskSpec(TaskFile(GetParam()));
  const sim::ModelPtr model = sim::LoadTaskModel(spec, {});
  const auto task = Registration(GetParam()).create(spec, *model);
  sim::DataPtr a(mj_makeData(model.get())), b(mj_makeData(model.get()));
  auto state = [&](mjData& d) {
    std::vector<double> s(d.qpos, d.qpos + model->nq);
    s.insert(s.end(), d.mocap_pos, d.mocap_pos + 3 * model->nmocap);
    s.insert(s.end(), d.ctrl, d.ctrl + model->nu);
    // Where every body is: a reset may move a body's frame (Meta-World's drawer) and no qpos.
    s.insert(s.end(), d.xpos, d.xpos + 3 * model->nbody);
    return s;
  };
  auto reset = [&](mjData& d, std::uint64_t seed) {
    task->ResetModel(*model, seed);  // this test's own model
    task->Reset(*model, d, seed);
  };
  reset(*a, 1000);
  for (int i = 0; i < 50; ++i) mj_step(model.get(), a.get());  // whatever came before is gone
  reset(*a, 1000);
  reset(*b, 1000);
  EXPECT_EQ(state(*a), state(*b));
  reset(*b, 1001);
  EXPECT_NE(state(*a), state(*b));
}

std::string TestName(const ::testing::TestParamInfo<TaskName>& info) {
  return info.param.embodiment + "_" + info.param.task;
}

INSTANTIATE_TEST_SUITE_P(EveryTask, TaskTest, ::testing::ValuesIn(Registered()), TestName);

// A missing keyframe is reported at task.yaml's line, with the keyframes the scene does define.
TEST(SceneTaskTest, AMissingKeyframeFailsWhenTheTaskIsBuiltAtTheTaskFilesLine) {
  const fs::path root = testing::UniqueTempPath("rsim_task_keyframe");
  fs::create_directories(root);
  fs::copy(fs::path(RSIM_SOURCE_DIR) / "embodiments" / "aloha", root / "aloha",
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
  const sim::TaskSpec spec = sim::LoadTaskSpec(task_yaml);
  const sim::ModelPtr model = sim::LoadModel(spec.scene_xml);
  EXPECT_THAT(BuildError(spec, *model, {"aloha", "transfer_cube"}),
              AllOf(HasSubstr(task_yaml.string() + ":" + std::to_string(line) + ":11: error: "),
                    HasSubstr("keyframe: task 'transfer_cube' resets to a keyframe that"),
                    HasSubstr("got 'homee'"), HasSubstr("expected one of home;"),
                    HasSubstr("did you mean 'home'?")));
  fs::remove_all(root);
}

}  // namespace
}  // namespace rsim::embodiments
