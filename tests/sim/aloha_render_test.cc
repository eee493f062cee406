// The ALOHA `top` camera: size, orientation, and that it shows the cube (a pixel test against a
// render of the empty table).

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>

#include "sim/egl_context.h"
#include "sim/mujoco_ptr.h"
#include "sim/renderer.h"
#include "sim/scene.h"

namespace rsim::sim {
namespace {

const std::filesystem::path kScene =
    std::filesystem::path(RSIM_SOURCE_DIR) / "embodiments/aloha/transfer_cube/scene.xml";

struct Centroid {
  double row = 0, col = 0;
  int pixels = 0;
};

// Centroid of the pixels that differ between two frames.
Centroid DifferenceCentroid(const std::vector<std::uint8_t>& a, const std::vector<std::uint8_t>& b,
                            int width, int height) {
  Centroid c;
  for (int r = 0; r < height; ++r) {
    for (int x = 0; x < width; ++x) {
      const std::size_t i = (static_cast<std::size_t>(r) * width + x) * 3;
      const int diff =
          std::abs(a[i] - b[i]) + std::abs(a[i + 1] - b[i + 1]) + std::abs(a[i + 2] - b[i + 2]);
      if (diff > 30) {
        c.row += r;
        c.col += x;
        ++c.pixels;
      }
    }
  }
  if (c.pixels > 0) {
    c.row /= c.pixels;
    c.col /= c.pixels;
  }
  return c;
}

TEST(AlohaRenderTest, TopCameraShowsTheCubeWhereTheWorldPutsIt) {
  auto context = EglContext::Create(RendererChoice::kAuto);
  const ModelPtr model = LoadModel(kScene);
  DataPtr data(mj_makeData(model.get()));
  const int top = mj_name2id(model.get(), mjOBJ_CAMERA, "top");
  ASSERT_GE(top, 0);
  Renderer renderer(*model, {.width = 640, .height = 480});
  const int cube = model->jnt_qposadr[mj_name2id(model.get(), mjOBJ_JOINT, "cube_joint")];
  auto render_with_cube_at = [&](double x, double y) {
    mj_resetDataKeyframe(model.get(), data.get(), mj_name2id(model.get(), mjOBJ_KEY, "home"));
    data->qpos[cube] = x;
    data->qpos[cube + 1] = y;
    mj_forward(model.get(), data.get());
    std::vector<std::uint8_t> rgb(renderer.frame_bytes());
    renderer.Render(*data, top, rgb);
    return rgb;
  };
  const auto empty = render_with_cube_at(5.0, 5.0);  // off the table, out of view
  ASSERT_EQ(empty.size(), 640u * 480u * 3u);
  EXPECT_FALSE(AnalyzeFrame(empty).constant);

  // Cube on the right (+x) and towards the front (y < 0.6, the camera's centre): it must appear
  // in the right half and the lower half of the image.
  const auto right_front = render_with_cube_at(0.15, 0.45);
  const Centroid a = DifferenceCentroid(empty, right_front, 640, 480);
  EXPECT_GT(a.pixels, 100);
  EXPECT_GT(a.col, 320);
  EXPECT_GT(a.row, 240);
  // Mirror it: left (-x) and towards the back (y > 0.6).
  const auto left_back = render_with_cube_at(-0.15, 0.75);
  const Centroid b = DifferenceCentroid(empty, left_back, 640, 480);
  EXPECT_GT(b.pixels, 100);
  EXPECT_LT(b.col, 320);
  EXPECT_LT(b.row, 240);
  // The cube is red.
  const std::size_t i =
      (static_cast<std::size_t>(a.row) * 640 + static_cast<std::size_t>(a.col)) * 3;
  EXPECT_GT(right_front[i], right_front[i + 1] + 40);
  EXPECT_GT(right_front[i], right_front[i + 2] + 40);
}

}  // namespace
}  // namespace rsim::sim
