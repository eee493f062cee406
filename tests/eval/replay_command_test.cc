// `rsim replay`: recorded observations through a skill's policy and chunk schedule, no physics.
// The in-tree act-aloha (ONNX, temporal ensembling, top camera at 128x96) replays an observation
// sequence deterministically, one call per step; what a replay cannot honour is refused by name.
// Equality with another implementation over an episode is import_lerobot_test.sh's (lerobot's
// select_action against rsim replay of the imported skill).

#include "eval/replay_command.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <sstream>

#include "core/error.h"
#include "nn/npy.h"
#include "nn/tensor.h"
#include "tests/temp_path.h"

namespace rsim::eval {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

class ReplayCommandTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = rsim::testing::UniqueTempPath("rsim_replay_test");
    fs::create_directories(dir_);
    ws_ = Workspace::Discover();
    // 6 steps: a state that moves, frames of a gradient that shifts.
    nn::Tensor state(nn::DType::kFloat32, {kSteps, 14});
    for (int i = 0; i < state.size(); ++i)
      state.data<float>()[i] = 0.01f * static_cast<float>(i % 29);
    nn::WriteNpy(dir_ / "state.npy", state);
    nn::Tensor frames(nn::DType::kUInt8, {kSteps, 96, 128, 3});
    for (int i = 0; i < frames.size(); ++i) {
      frames.data<std::uint8_t>()[i] = static_cast<std::uint8_t>((i / 7) % 251);
    }
    nn::WriteNpy(dir_ / "top.npy", frames);
    nn::WriteNpy(dir_ / "small.npy", nn::Tensor(nn::DType::kUInt8, {kSteps, 48, 64, 3}));
  }
  void TearDown() override { fs::remove_all(dir_); }

  ReplayOptions Options(const std::string& out) {
    return {.skill = "act-aloha",
            .state = (dir_ / "state.npy").string(),
            .images = {"observation.images.top=" + (dir_ / "top.npy").string()},
            .out = (dir_ / out).string()};
  }
  std::string Refusal(const ReplayOptions& o) {
    std::ostringstream out, err;
    try {
      ReplayCommand(ws_, o, out, err);
    } catch (const InputError& e) {
      return e.what();
    }
    return "(no error)";
  }

  static constexpr std::int64_t kSteps = 6;
  fs::path dir_;
  Workspace ws_;
};

TEST_F(ReplayCommandTest, AnEnsembledSkillGetsOneCallPerStepAndTheSameActionsTwice) {
  std::ostringstream out, err;
  ASSERT_EQ(ReplayCommand(ws_, Options("a.npy"), out, err), 0);
  EXPECT_THAT(out.str(), HasSubstr("replayed 6 steps (6 policy calls)"));
  ASSERT_EQ(ReplayCommand(ws_, Options("b.npy"), out, err), 0);
  const nn::Tensor a = nn::ReadNpy(dir_ / "a.npy"), b = nn::ReadNpy(dir_ / "b.npy");
  ASSERT_EQ(a.shape(), (std::vector<std::int64_t>{kSteps, 14}));
  ASSERT_EQ(a.dtype(), nn::DType::kFloat64);
  for (std::int64_t i = 0; i < a.size(); ++i) {
    ASSERT_TRUE(std::isfinite(a.data<double>()[i]));
    ASSERT_EQ(a.data<double>()[i], b.data<double>()[i]) << "element " << i;
  }
  // Ensembled: step 1 blends two chunks, so it is not the first chunk's second row alone; the
  // actions move with the observations.
  EXPECT_NE(a.data<double>()[0], a.data<double>()[14]);
}

TEST_F(ReplayCommandTest, WhatAReplayCannotHonourIsRefusedByName) {
  ReplayOptions o = Options("x.npy");
  o.skill = "scripted-aloha-transfer-cube";
  EXPECT_THAT(Refusal(o), HasSubstr("--skill: error: the policy reads the simulator, which a "
                                    "replay does not have; got scripted_transfer_cube"));
  o = Options("x.npy");
  o.images = {"observation.images.top=" + (dir_ / "small.npy").string()};
  EXPECT_THAT(Refusal(o), HasSubstr("expected uint8 [6, 96, 128, 3]"));
  o = Options("x.npy");
  o.images = {};
  EXPECT_THAT(Refusal(o), HasSubstr("no sequence for a camera the policy observes; expected "
                                    "--image observation.images.top=FILE.npy"));
  o = Options("x.npy");
  o.images.push_back("observation.images.angle=" + (dir_ / "top.npy").string());
  EXPECT_THAT(Refusal(o), HasSubstr("not a camera the policy observes"));
  o = Options("x.npy");
  o.state = (dir_ / "top.npy").string();
  EXPECT_THAT(Refusal(o), HasSubstr("not a state sequence; got uint8[6, 96, 128, 3]; expected "
                                    "float32 or float64 [T, 14]"));
  EXPECT_FALSE(fs::exists(dir_ / "x.npy"));
}

}  // namespace
}  // namespace rsim::eval
