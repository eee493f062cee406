#include "sim/renderer.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <string>
#include <thread>
#include <vector>

#include "sim/egl_context.h"
#include "sim/mujoco_ptr.h"
#include "sim/scene.h"

namespace rsim::sim {
namespace {

using ::testing::HasSubstr;

// A red box at world (-0.3, 0.25) on a grey plane, seen straight down by camera `top` (camera
// x = world +x = image right, camera y = world +y = image up): the box lies in the upper-left
// quadrant of the image. Camera `sky` looks straight up at nothing.
constexpr char kBoxScene[] = R"(
<mujoco>
  <visual><global offwidth="320" offheight="240"/></visual>
  <worldbody>
    <light pos="0 0 3" dir="0 0 -1" directional="true"/>
    <geom name="floor" type="plane" size="3 3 0.1" rgba="0.5 0.5 0.5 1"/>
    <body name="box" pos="-0.3 0.25 0.15">
      <geom type="box" size="0.15 0.15 0.15" rgba="1 0 0 1"/>
    </body>
    <camera name="top" pos="0 0 2" xyaxes="1 0 0 0 1 0" fovy="45"/>
    <camera name="sky" pos="0 0 1" xyaxes="1 0 0 0 -1 0" fovy="45"/>
  </worldbody>
</mujoco>
)";

constexpr int kWidth = 64;
constexpr int kHeight = 48;

struct Frame {
  std::vector<std::uint8_t> rgb;
  int width = 0;
  int height = 0;
};

// Renders camera `camera` of `model` on the calling thread with a fresh context.
Frame RenderOnce(const mjModel& model, const char* camera, const RenderOptions& options) {
  auto context = EglContext::Create(RendererChoice::kAuto);
  DataPtr data(mj_makeData(&model));
  mj_forward(&model, data.get());
  Renderer renderer(model, options);
  Frame frame{std::vector<std::uint8_t>(renderer.frame_bytes()), options.width, options.height};
  renderer.Render(*data, mj_name2id(&model, mjOBJ_CAMERA, camera), frame.rgb);
  return frame;
}

TEST(EglContextTest, AutoGivesLlvmpipeOrAGpu) {
  auto context = EglContext::Create(RendererChoice::kAuto);
  ASSERT_NE(context, nullptr);
  EXPECT_FALSE(context->gl_version().empty());
  EXPECT_FALSE(context->gl_vendor().empty());
  EXPECT_TRUE(context->is_gpu() || context->gl_renderer().find("llvmpipe") != std::string::npos)
      << context->gl_renderer();
  EXPECT_EQ(context->is_gpu(), !IsSoftwareRenderer(context->gl_renderer()));
  context->MakeCurrent();  // idempotent on the owning thread
}

TEST(EglContextTest, CpuIsSoftware) {
  auto context = EglContext::Create(RendererChoice::kCpu);
  EXPECT_FALSE(context->is_gpu()) << context->gl_renderer();
}

TEST(EglContextTest, GpuWithoutAGpuThrowsNamingWhatWasFound) {
  if (EglContext::Create(RendererChoice::kAuto)->is_gpu()) {
    GTEST_SKIP() << "a GPU EGL device is present";
  }
  try {
    EglContext::Create(RendererChoice::kGpu);
    FAIL() << "kGpu succeeded without a GPU";
  } catch (const RenderError& e) {
    EXPECT_THAT(e.what(), HasSubstr("no GPU device")) << e.what();
  }
}

TEST(EglContextTest, SoftwareRendererNames) {
  EXPECT_TRUE(IsSoftwareRenderer("llvmpipe (LLVM 15.0.6, 256 bits)"));
  EXPECT_TRUE(IsSoftwareRenderer("softpipe"));
  EXPECT_FALSE(IsSoftwareRenderer("NVIDIA H100 80GB HBM3/PCIe/SSE2"));
}

TEST(RendererTest, BoxIsInTheUpperLeftQuadrant) {
  ModelPtr model = LoadModelFromString(kBoxScene);
  const Frame frame = RenderOnce(*model, "top", {.width = kWidth, .height = kHeight});
  ASSERT_EQ(frame.rgb.size(), std::size_t{kWidth * kHeight * 3});
  const FrameStats stats = AnalyzeFrame(frame.rgb);
  EXPECT_FALSE(stats.constant);
  EXPECT_LT(stats.min, stats.max);

  double sum_x = 0, sum_y = 0;
  int red = 0;
  for (int y = 0; y < kHeight; ++y) {
    for (int x = 0; x < kWidth; ++x) {
      const std::uint8_t* p = &frame.rgb[static_cast<std::size_t>((y * kWidth + x) * 3)];
      if (p[0] > 80 && p[0] > 2 * p[1] && p[0] > 2 * p[2]) {
        sum_x += x;
        sum_y += y;
        ++red;
      }
    }
  }
  ASSERT_GT(red, 10) << "no red box in the image";
  const double cx = sum_x / red;
  const double cy = sum_y / red;
  // Row 0 is the top (world +y) and column 0 the left (world -x): no flip, no mirror.
  EXPECT_LT(cx, kWidth / 2.0);
  EXPECT_LT(cy, kHeight / 2.0);
  // Pinhole projection of the box top (z = 0.3, 1.7 below the camera): image centre plus
  // world offset / half-extent of the view at that depth.
  const double half_height = 1.7 * std::tan(22.5 * mjPI / 180);
  const double half_width = half_height * kWidth / kHeight;
  EXPECT_NEAR(cx, kWidth / 2.0 * (1 - 0.3 / half_width) - 0.5, 2.0);
  EXPECT_NEAR(cy, kHeight / 2.0 * (1 - 0.25 / half_height) - 0.5, 2.0);
  // The grey floor fills the rest of the frame.
  const std::uint8_t* corner =
      &frame.rgb[static_cast<std::size_t>(((kHeight - 1) * kWidth + kWidth - 1) * 3)];
  EXPECT_EQ(corner[0], corner[1]);
  EXPECT_EQ(corner[1], corner[2]);
  EXPECT_GT(corner[0], 20);
}

TEST(RendererTest, ShadowsAndMsaaRender) {
  ModelPtr model = LoadModelFromString(kBoxScene);
  const Frame frame = RenderOnce(
      *model, "top", {.width = kWidth, .height = kHeight, .shadows = true, .msaa_samples = 4});
  EXPECT_FALSE(AnalyzeFrame(frame.rgb).constant);
}

TEST(RendererTest, EmptySkyIsAConstantFrame) {
  ModelPtr model = LoadModelFromString(kBoxScene);
  const Frame frame = RenderOnce(*model, "sky", {.width = kWidth, .height = kHeight});
  const FrameStats stats = AnalyzeFrame(frame.rgb);
  EXPECT_TRUE(stats.constant) << "min " << int{stats.min} << " max " << int{stats.max};
  EXPECT_EQ(stats.min, stats.max);
}

TEST(RendererTest, TwoThreadsRenderBitIdenticalFrames) {
  ModelPtr model = LoadModelFromString(kBoxScene);
  const RenderOptions options{.width = kWidth, .height = kHeight};
  Frame a, b;
  std::string error_a, error_b;
  auto work = [&](Frame* out, std::string* error) {
    try {
      *out = RenderOnce(*model, "top", options);
    } catch (const std::exception& e) {
      *error = e.what();
    }
  };
  std::thread first(work, &a, &error_a);
  std::thread second(work, &b, &error_b);
  first.join();
  second.join();
  ASSERT_EQ(error_a, "");
  ASSERT_EQ(error_b, "");
  ASSERT_EQ(a.rgb.size(), b.rgb.size());
  EXPECT_TRUE(a.rgb == b.rgb);
  EXPECT_FALSE(AnalyzeFrame(a.rgb).constant);
}

TEST(RendererTest, RepeatedRendersAreIdentical) {
  ModelPtr model = LoadModelFromString(kBoxScene);
  auto context = EglContext::Create(RendererChoice::kAuto);
  DataPtr data(mj_makeData(model.get()));
  mj_forward(model.get(), data.get());
  Renderer renderer(*model, {.width = kWidth, .height = kHeight});
  std::vector<std::uint8_t> first(renderer.frame_bytes()), second(renderer.frame_bytes());
  renderer.Render(*data, 0, first);
  renderer.Render(*data, 0, second);
  EXPECT_TRUE(first == second);
  EXPECT_FALSE(renderer.geoms_exhausted());
}

TEST(RendererTest, RefusesBadInputs) {
  ModelPtr model = LoadModelFromString(kBoxScene);
  auto context = EglContext::Create(RendererChoice::kAuto);
  DataPtr data(mj_makeData(model.get()));
  mj_forward(model.get(), data.get());
  // Larger than <global offwidth="320" offheight="240"/>.
  try {
    Renderer too_big(*model, {.width = 640, .height = 480});
    FAIL() << "rendered beyond the offscreen buffer";
  } catch (const RenderError& e) {
    EXPECT_THAT(e.what(), HasSubstr("offwidth")) << e.what();
  }
  EXPECT_THROW(Renderer(*model, {.width = 0, .height = 48}), RenderError);
  Renderer renderer(*model, {.width = kWidth, .height = kHeight});
  std::vector<std::uint8_t> rgb(renderer.frame_bytes());
  EXPECT_THROW(renderer.Render(*data, 2, rgb), RenderError);
  EXPECT_THROW(renderer.Render(*data, -1, rgb), RenderError);
  std::vector<std::uint8_t> small(rgb.size() - 3);
  EXPECT_THROW(renderer.Render(*data, 0, small), RenderError);
}

TEST(RendererTest, NeedsACurrentContext) {
  ModelPtr model = LoadModelFromString(kBoxScene);
  std::string message;
  std::thread bare([&] {
    try {
      Renderer renderer(*model, {.width = kWidth, .height = kHeight});
    } catch (const RenderError& e) {
      message = e.what();
    }
  });
  bare.join();
  EXPECT_THAT(message, HasSubstr("no EGL OpenGL context is current"));
}

TEST(AnalyzeFrameTest, Statistics) {
  const std::vector<std::uint8_t> black(12, 0);
  const FrameStats b = AnalyzeFrame(black);
  EXPECT_TRUE(b.constant);
  EXPECT_EQ(b.max, 0);
  const std::vector<std::uint8_t> mixed = {10, 20, 30, 10, 20, 30, 0, 0, 60};
  const FrameStats m = AnalyzeFrame(mixed);
  EXPECT_FALSE(m.constant);
  EXPECT_EQ(m.min, 0);
  EXPECT_EQ(m.max, 60);
  EXPECT_DOUBLE_EQ(m.mean, 180.0 / 9);
  // Same bytes but not the same pixels: {1,2,3} vs {2,3,1}.
  EXPECT_FALSE(AnalyzeFrame(std::vector<std::uint8_t>{1, 2, 3, 2, 3, 1}).constant);
  EXPECT_TRUE(AnalyzeFrame({}).constant);
  EXPECT_THROW(AnalyzeFrame(std::vector<std::uint8_t>(4)), RenderError);
}

}  // namespace
}  // namespace rsim::sim
