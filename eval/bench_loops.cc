#include "eval/bench_loops.h"

#include <functional>
#include <memory>
#include <string>
#include <thread>

#include <mujoco/mujoco.h>

#include "core/error.h"
#include "eval/cli.h"
#include "sim/egl_context.h"
#include "sim/mujoco_ptr.h"
#include "sim/renderer.h"

namespace rsim::eval::bench {
namespace {

// A bare MuJoCo episode loop on the shared model: the task's reset (same initial state as rsim's
// episode with that seed), then steps x substeps mj_step with ctrl left at the reset's value.
class BareStepper {
 public:
  BareStepper(const Session& session)
      : task_(session.task().create(session.spec(), session.model())),
        own_model_(task_->WritesModelAtReset() ? sim::CopyModel(session.model()) : nullptr),
        model_(own_model_ ? *own_model_ : session.model()),
        data_(mj_makeData(&model_)),
        steps_(session.rollout().max_steps),
        substeps_(session.rollout().substeps) {}

  // Returns the physics steps taken.
  std::int64_t Run(std::uint64_t seed) {
    mjData* d = data_.get();
    if (own_model_) task_->ResetModel(*own_model_, seed);
    task_->Reset(model_, *d, seed);
    for (int step = 0; step < steps_; ++step) {
      for (int s = 0; s < substeps_; ++s) mj_step(&model_, d);
    }
    return static_cast<std::int64_t>(steps_) * substeps_;
  }

 private:
  std::unique_ptr<sim::Task> task_;
  sim::ModelPtr own_model_;  // for a task that writes its model at reset
  const mjModel& model_;
  sim::DataPtr data_;
  int steps_;
  int substeps_;
};

// Physics steps of rsim episodes (the runner's control steps times substeps).
std::int64_t RunRsim(Worker& worker, std::uint64_t seed, int substeps, std::string* fault) {
  const EpisodeResult r = worker.Run(seed);
  if (r.outcome != Outcome::kCompleted && fault->empty()) {
    *fault = std::string(OutcomeName(r.outcome)) + ": " + r.detail;
  }
  return static_cast<std::int64_t>(r.steps) * substeps;
}

// Physics steps per second of `threads` loops in parallel, each running `episodes` episodes
// through `run(thread, seed)`.
double Throughput(int threads, int episodes,
                  const std::function<std::int64_t(int, std::uint64_t)>& run) {
  std::vector<std::int64_t> steps(static_cast<std::size_t>(threads), 0);
  auto loop = [&](int t) {
    for (int e = 0; e < episodes; ++e) {
      steps[static_cast<std::size_t>(t)] += run(t, static_cast<std::uint64_t>(e));
    }
  };
  const auto start = Clock::now();
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t) pool.emplace_back(loop, t);
  loop(0);
  for (auto& th : pool) th.join();
  const double seconds = SecondsSince(start);
  std::int64_t total = 0;
  for (const auto s : steps) total += s;
  return static_cast<double>(total) / seconds;
}

// The bare mjr loop: its own scene and GL context on the current EGL context, MSAA, shadows and
// reflections off, mjv_updateScene + mjr_render + mjr_readPixels per frame.
class BareRenderer {
 public:
  BareRenderer(const mjModel& model, int width, int height)
      : model_(model), viewport_{0, 0, width, height} {
    mjv_defaultScene(&scene_);
    mjv_defaultCamera(&camera_);
    mjv_defaultOption(&option_);
    mjr_defaultContext(&context_);
    const sim::ModelPtr copy(mj_copyModel(nullptr, &model));
    if (copy == nullptr) throw Error("bench: could not copy the model");
    copy->vis.quality.offsamples = 0;
    mjv_makeScene(copy.get(), &scene_, 2000);
    mjr_makeContext(copy.get(), &context_, mjFONTSCALE_100);
    scene_.flags[mjRND_SHADOW] = 0;
    scene_.flags[mjRND_REFLECTION] = 0;
    rgb_.resize(static_cast<std::size_t>(width) * static_cast<std::size_t>(height) * 3);
  }
  ~BareRenderer() {
    mjr_freeContext(&context_);
    mjv_freeScene(&scene_);
  }
  BareRenderer(const BareRenderer&) = delete;
  BareRenderer& operator=(const BareRenderer&) = delete;

  void Bind(int camera_id) {
    mjr_setBuffer(mjFB_OFFSCREEN, &context_);
    camera_.type = mjCAMERA_FIXED;
    camera_.fixedcamid = camera_id;
  }
  void Frame(mjData& data) {
    mjv_updateScene(&model_, &data, &option_, nullptr, &camera_, mjCAT_ALL, &scene_);
    mjr_render(viewport_, &scene_, &context_);
    mjr_readPixels(rgb_.data(), nullptr, viewport_, &context_);
  }

 private:
  const mjModel& model_;
  mjrRect viewport_;
  mjvScene scene_;
  mjvCamera camera_;
  mjvOption option_;
  mjrContext context_;
  std::vector<std::uint8_t> rgb_;
};

}  // namespace

PhysicsRuns MeasurePhysics(const Session& session, const Sizes& sizes, std::ostream& out) {
  const int substeps = session.rollout().substeps;
  const std::uint64_t seed0 = 0;
  std::string fault;
  // 1 and 2 workers of each kind, built up front (physics only: no EGL context needed).
  std::vector<std::unique_ptr<Worker>> workers;
  std::vector<std::unique_ptr<BareStepper>> bares;
  for (int t = 0; t < 2; ++t) {
    workers.push_back(std::make_unique<Worker>(session));
    bares.push_back(std::make_unique<BareStepper>(session));
  }
  auto rsim_run = [&](int t, std::uint64_t e) {
    return RunRsim(*workers[static_cast<std::size_t>(t)], seed0 + e, substeps, &fault);
  };
  auto bare_run = [&](int t, std::uint64_t e) {
    return bares[static_cast<std::size_t>(t)]->Run(seed0 + e);
  };
  // Warm-up: page in the model, the caches and the runners' buffers.
  Throughput(1, 1, rsim_run);
  Throughput(1, 1, bare_run);

  // Rollout vs bare, one thread, interleaved (alternating which goes first).
  PhysicsRuns runs;
  for (int r = 0; r < sizes.repeats; ++r) {
    double a = 0, b = 0;
    if (r % 2 == 0) {
      a = Throughput(1, sizes.episodes, rsim_run);
      b = Throughput(1, sizes.episodes, bare_run);
    } else {
      b = Throughput(1, sizes.episodes, bare_run);
      a = Throughput(1, sizes.episodes, rsim_run);
    }
    const double a2 = Throughput(2, sizes.episodes, rsim_run);
    const double b2 = Throughput(2, sizes.episodes, bare_run);
    runs.rsim_1_thread.push_back(a);
    runs.bare_1_thread.push_back(b);
    runs.rsim_2_threads.push_back(a2);
    runs.bare_2_threads.push_back(b2);
    runs.step_ratio.push_back(a / b);
    runs.scaling.push_back(a2 / a);
    runs.bare_scaling.push_back(b2 / b);
    out << "  physics repeat " << r + 1 << "/" << sizes.repeats << ": rsim " << a
        << " steps/s, bare " << b << " (1 thread); rsim " << a2 << ", bare " << b2
        << " (2 threads)\n";
  }
  if (!fault.empty()) throw Error("bench: an rsim episode did not complete: " + fault);

  return runs;
}

RenderRuns MeasureRendering(const Session& session, const Sizes& sizes, std::ostream& out) {
  const mjModel& model = session.model();
  const std::uint64_t seed0 = 0;
  // Rendering: both renderers on one EGL context, same state, same camera.
  RenderRuns runs;
  {
    const auto context = sim::EglContext::Create(ParseRendererChoice("auto"));
    runs.gl = {{"renderer", context->gl_renderer()},
               {"vendor", context->gl_vendor()},
               {"version", context->gl_version()},
               {"platform", context->platform()},
               {"is_gpu", context->is_gpu()}};
    const int camera = mj_name2id(&model, mjOBJ_CAMERA, "top");
    if (camera < 0) throw Error("bench: the aloha scene has no camera 'top'");
    sim::Renderer renderer(
        model,
        {.width = kRenderWidth, .height = kRenderHeight, .shadows = false, .msaa_samples = 0});
    BareRenderer bare(model, kRenderWidth, kRenderHeight);
    std::vector<std::uint8_t> rgb(renderer.frame_bytes());
    const sim::DataPtr data(mj_makeData(&model));
    const auto task = session.task().create(session.spec(), model);
    task->Reset(model, *data, seed0);
    for (int s = 0; s < 50; ++s) mj_step(&model, data.get());
    auto time_rsim = [&] {
      const auto start = Clock::now();
      for (int f = 0; f < sizes.frames; ++f) renderer.Render(*data, camera, rgb);
      return 1000.0 * SecondsSince(start) / sizes.frames;
    };
    auto time_bare = [&] {
      bare.Bind(camera);
      const auto start = Clock::now();
      for (int f = 0; f < sizes.frames; ++f) bare.Frame(*data);
      return 1000.0 * SecondsSince(start) / sizes.frames;
    };
    for (int f = 0; f < 3; ++f) renderer.Render(*data, camera, rgb);  // warm-up
    bare.Bind(camera);
    for (int f = 0; f < 3; ++f) bare.Frame(*data);
    for (int r = 0; r < sizes.repeats; ++r) {
      double a = 0, b = 0;
      if (r % 2 == 0) {
        a = time_rsim();
        b = time_bare();
      } else {
        b = time_bare();
        a = time_rsim();
      }
      runs.rsim_ms.push_back(a);
      runs.bare_ms.push_back(b);
      runs.ratio.push_back(a / b);
      out << "  render repeat " << r + 1 << "/" << sizes.repeats << ": rsim " << a
          << " ms/frame, bare " << b << " ms/frame\n";
    }
  }
  return runs;
}

}  // namespace rsim::eval::bench
