#pragma once

// `rsim bench`, step 2: the bare loops. rsim's episode runner and renderer, each beside the bare
// MuJoCo loop doing the same work on the same model, repeated with alternating order, so that
// their ratio is rsim's overhead and not the machine's mood.

#include <ostream>
#include <vector>

#include <nlohmann/json.hpp>

#include "eval/bench_probe.h"
#include "eval/session.h"

namespace rsim::eval::bench {

inline constexpr int kRenderWidth = 640;
inline constexpr int kRenderHeight = 480;

// Physics steps per second, one value per repeat.
struct PhysicsRuns {
  std::vector<double> rsim_1_thread, bare_1_thread, rsim_2_threads, bare_2_threads;
  std::vector<double> step_ratio;    // rsim / bare, one thread, per repeat
  std::vector<double> scaling;       // rsim 2 threads / rsim 1 thread
  std::vector<double> bare_scaling;  // the same for the bare loop
};
// EpisodeRunner episodes (the session's policy, no cameras) against a bare mj_step loop with the
// same task reset, model and substeps, 1 and 2 threads sharing the model. Throws rsim::Error if
// an rsim episode does not complete.
PhysicsRuns MeasurePhysics(const Session& session, const Sizes& sizes, std::ostream& out);

// Milliseconds per frame, one value per repeat, and the GL the frames were drawn with.
struct RenderRuns {
  std::vector<double> rsim_ms, bare_ms, ratio;
  nlohmann::json gl;
};
// sim::Renderer::Render against a bare mjv_updateScene + mjr_render + mjr_readPixels loop on
// one EGL context, camera `top` at kRenderWidth x kRenderHeight, shadows and MSAA off, on the
// state 50 steps after the reset of seed 0. Throws rsim::Error (no EGL, no camera `top`).
RenderRuns MeasureRendering(const Session& session, const Sizes& sizes, std::ostream& out);

}  // namespace rsim::eval::bench
