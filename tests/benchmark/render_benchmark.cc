// A bare mjv_updateScene + mjr_render + mjr_readPixels loop against rsim's Renderer: the ALOHA
// `top` camera at 640x480, shadows, reflections and MSAA off, on one headless EGL context.

#include <benchmark/benchmark.h>

#include <filesystem>
#include <memory>
#include <vector>

#include "embodiments/registry.h"
#include "sim/egl_context.h"
#include "sim/renderer.h"
#include "sim/scene.h"
#include "sim/task.h"

namespace rsim {
namespace {

constexpr int kWidth = 640;
constexpr int kHeight = 480;

struct Scene {
  Scene()
      : spec(sim::LoadTaskSpec(std::filesystem::path(RSIM_SOURCE_DIR) /
                               "embodiments/aloha/transfer_cube/task.yaml")),
        model(sim::LoadModel(spec.scene_xml)),
        data(mj_makeData(model.get())),
        camera(mj_name2id(model.get(), mjOBJ_CAMERA, "top")) {
    embodiments::Builtin()
        .FindTask("aloha", "transfer_cube")
        .create(spec, *model)
        ->Reset(*model, *data, 0);
    for (int s = 0; s < 50; ++s) mj_step(model.get(), data.get());
  }
  sim::TaskSpec spec;
  sim::ModelPtr model;
  sim::DataPtr data;
  int camera;
};

// Both benchmarks run on the main thread: one EGL context for the process.
Scene& TheScene() {
  static Scene scene;
  return scene;
}
sim::EglContext& TheContext() {
  static const std::unique_ptr<sim::EglContext> context =
      sim::EglContext::Create(sim::RendererChoice::kAuto);
  return *context;
}

void BM_BareMjrRender(benchmark::State& state) {
  sim::EglContext& egl = TheContext();
  Scene& s = TheScene();
  const sim::ModelPtr copy(mj_copyModel(nullptr, s.model.get()));
  copy->vis.quality.offsamples = 0;
  mjvScene scene;
  mjvCamera camera;
  mjvOption option;
  mjrContext context;
  mjv_defaultScene(&scene);
  mjv_defaultCamera(&camera);
  mjv_defaultOption(&option);
  mjr_defaultContext(&context);
  mjv_makeScene(copy.get(), &scene, 2000);
  mjr_makeContext(copy.get(), &context, mjFONTSCALE_100);
  mjr_setBuffer(mjFB_OFFSCREEN, &context);
  scene.flags[mjRND_SHADOW] = 0;
  scene.flags[mjRND_REFLECTION] = 0;
  camera.type = mjCAMERA_FIXED;
  camera.fixedcamid = s.camera;
  std::vector<unsigned char> rgb(static_cast<std::size_t>(kWidth) * kHeight * 3);
  const mjrRect viewport{0, 0, kWidth, kHeight};
  for (auto _ : state) {
    mjv_updateScene(s.model.get(), s.data.get(), &option, nullptr, &camera, mjCAT_ALL, &scene);
    mjr_render(viewport, &scene, &context);
    mjr_readPixels(rgb.data(), nullptr, viewport, &context);
    benchmark::DoNotOptimize(rgb[0]);
  }
  mjr_freeContext(&context);
  mjv_freeScene(&scene);
  state.SetLabel(egl.gl_renderer());
}
BENCHMARK(BM_BareMjrRender)->Unit(benchmark::kMillisecond);

void BM_RsimRenderer(benchmark::State& state) {
  sim::EglContext& egl = TheContext();
  Scene& s = TheScene();
  sim::Renderer renderer(*s.model,
                         {.width = kWidth, .height = kHeight, .shadows = false, .msaa_samples = 0});
  std::vector<std::uint8_t> rgb(renderer.frame_bytes());
  for (auto _ : state) {
    renderer.Render(*s.data, s.camera, rgb);
    benchmark::DoNotOptimize(rgb[0]);
  }
  state.SetLabel(egl.gl_renderer());
}
BENCHMARK(BM_RsimRenderer)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace rsim

BENCHMARK_MAIN();
