#pragma once

// Offscreen rendering of a fixed MJCF camera into an RGB image, through MuJoCo's classic OpenGL
// renderer, on the EglContext current on the calling thread (sim/egl_context.h).
//
// Threads: a Renderer belongs to the thread (and the EglContext) it was built on: construct,
// Render() and destroy it there, with that context current. Renderers on different threads,
// each with its own EglContext, may share one const mjModel.

#include <cstdint>
#include <span>
#include <vector>

#include <mujoco/mujoco.h>

#include "sim/egl_context.h"

namespace rsim::sim {

struct RenderOptions {
  int width = 0;         // image size in pixels; must fit the model's offscreen buffer
  int height = 0;        //   (<visual><global offwidth=... offheight=.../>)
  bool shadows = false;  // shadows and reflections; costly on llvmpipe (one pass per light)
  int msaa_samples = 0;  // offscreen multisampling (0 = off; 4 is MuJoCo's default)
};

class Renderer {
 public:
  // Prepares rendering of `model` at options.width x options.height. `model` is not modified
  // and must outlive the Renderer: the Renderer keeps a pointer to it for every frame, plus a
  // private copy only while mjr_makeContext runs (to set the MSAA sample count and, with
  // shadows off, the shadow map size, which MuJoCo reads from the model at that time).
  // Throws RenderError if no EGL context is current on this thread, if the size is not
  // positive, if msaa_samples is negative, if MuJoCo raises an error in mjr_makeContext (its
  // message), if the offscreen framebuffer is incomplete or an OpenGL error is pending, or if
  // the model's offscreen buffer is smaller than the requested size.
  Renderer(const mjModel& model, const RenderOptions& options);
  // Frees the MuJoCo scene and GL objects; the EglContext must still be current. Never throws.
  ~Renderer();

  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  // Renders MJCF camera `camera_id` (0 <= camera_id < model.ncam) for the state in `data` (a
  // mjData made for the same model; call mj_forward or mj_step first) into `rgb_out`: HWC RGB,
  // width * height * 3 bytes, row 0 = top of the image, column 0 = left. Allocates nothing.
  // mjv_updateScene takes a mutable mjData and uses its stack as scratch space (restored on
  // return), so `data` must not be in use by another thread during the call.
  // Throws RenderError if camera_id is out of range, rgb_out has the wrong size, MuJoCo raises
  // an error while building or drawing the scene, or OpenGL reports an error.
  void Render(const mjData& data, int camera_id, std::span<std::uint8_t> rgb_out);

  int width() const { return options_.width; }
  int height() const { return options_.height; }
  const RenderOptions& options() const { return options_; }
  // Bytes of one frame: width * height * 3.
  std::size_t frame_bytes() const;
  // True if the last Render() ran out of room in the scene's geom buffer and drew only part of
  // the model (MuJoCo's mjvScene::status).
  bool geoms_exhausted() const { return scene_.status != 0; }

 private:
  const mjModel* model_;
  RenderOptions options_;
  mjvScene scene_;
  mjvCamera camera_;
  mjvOption option_;
  mjrContext context_;
  std::vector<std::uint8_t> row_;  // one image row: scratch for the vertical flip
  bool scene_made_ = false;
  bool context_made_ = false;
};

// Summary of an RGB frame: rsim reports a constant frame (all black, all sky) instead of
// silently feeding it to a policy.
struct FrameStats {
  std::uint8_t min = 0;  // over every channel of every pixel
  std::uint8_t max = 0;
  double mean = 0.0;
  bool constant = true;  // every pixel has the same RGB value (true for an empty frame)
};

// Statistics of an HWC RGB frame. Throws RenderError if rgb.size() is not a multiple of 3.
FrameStats AnalyzeFrame(std::span<const std::uint8_t> rgb);

}  // namespace rsim::sim
