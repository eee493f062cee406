// Every task scene under scenes/: it loads, its robot file describes it, it holds still for one
// second of physics with no action applied (the reset's controls) without MuJoCo warnings, and
// every camera its robot declares renders a non-constant image. New scenes are covered by
// being added to scenes/.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>

#include "manifest/compatibility.h"
#include "manifest/robot_description.h"
#include "sim/egl_context.h"
#include "sim/renderer.h"
#include "sim/scene.h"
#include "sim/task.h"

namespace rsim::sim {
namespace {

namespace fs = std::filesystem;

std::vector<std::string> TaskFiles() {
  std::vector<std::string> files;
  for (const auto& embodiment : fs::directory_iterator(fs::path(RSIM_SOURCE_DIR) / "scenes")) {
    if (!embodiment.is_directory()) continue;
    for (const auto& task : fs::directory_iterator(embodiment.path())) {
      if (fs::is_regular_file(task.path() / "task.yaml")) {
        files.push_back((task.path() / "task.yaml").string());
      }
    }
  }
  std::sort(files.begin(), files.end());
  return files;
}

class SceneSmokeTest : public ::testing::TestWithParam<std::string> {};

TEST_P(SceneSmokeTest, LoadsHoldsStillAndRendersEveryCamera) {
  const TaskSpec spec = LoadTaskSpec(GetParam());
  const ModelPtr model = LoadModel(spec.scene_xml);
  const manifest::LoadedRobot robot = manifest::LoadRobot(spec.robot_file);
  for (const auto& check : manifest::VerifyRobotAgainstScene(
           robot.robot, ExtractSurface(*model, spec.scene_xml.string()))) {
    EXPECT_TRUE(check.passed) << check.what << "; expected " << check.expected << "; found "
                              << check.found;
  }
  const auto task = FindTask(spec.embodiment, spec.name).create(spec, *model);
  DataPtr data(mj_makeData(model.get()));
  task->Reset(*model, *data, /*seed=*/0);
  const int steps = static_cast<int>(std::round(1.0 / model->opt.timestep));
  for (int i = 0; i < steps; ++i) mj_step(model.get(), data.get());
  for (int w = 0; w < mjNWARNING; ++w) {
    EXPECT_EQ(data->warning[w].number, 0) << "MuJoCo warning " << w << " after one second";
  }
  for (int i = 0; i < model->nq; ++i) ASSERT_TRUE(std::isfinite(data->qpos[i]));

  auto context = EglContext::Create(RendererChoice::kAuto);
  for (const auto& camera : robot.robot.cameras) {
    const int id = mj_name2id(model.get(), mjOBJ_CAMERA, camera.mjcf_name().c_str());
    ASSERT_GE(id, 0) << camera.name;
    Renderer renderer(*model, {.width = static_cast<int>(camera.width),
                               .height = static_cast<int>(camera.height)});
    std::vector<std::uint8_t> rgb(renderer.frame_bytes());
    renderer.Render(*data, id, rgb);
    EXPECT_FALSE(AnalyzeFrame(rgb).constant)
        << "camera " << camera.name << " renders a constant image";
  }
}

std::string TestName(const ::testing::TestParamInfo<std::string>& info) {
  const fs::path p(info.param);
  std::string name =
      p.parent_path().parent_path().filename().string() + "_" + p.parent_path().filename().string();
  for (char& c : name) {
    if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
  }
  return name;
}

INSTANTIATE_TEST_SUITE_P(EveryScene, SceneSmokeTest, ::testing::ValuesIn(TaskFiles()), TestName);

}  // namespace
}  // namespace rsim::sim
