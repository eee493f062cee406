#include "sim/renderer.h"

#define GL_GLEXT_PROTOTYPES 1
#include <EGL/egl.h>
#include <GL/gl.h>
#include <GL/glext.h>

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <string>

#include "sim/mujoco_errors.h"
#include "sim/mujoco_ptr.h"

namespace rsim::sim {
namespace {

std::string Hex(unsigned value) {
  char buffer[16];
  std::snprintf(buffer, sizeof(buffer), "0x%04X", value);
  return buffer;
}

std::string Size(int width, int height) {
  return std::to_string(width) + "x" + std::to_string(height);
}

// Room for every model geom and site plus decorations (MuJoCo's default mjvOption draws sites
// in groups 0-2 and a few decor geoms such as lights and frames only when enabled).
int MaxGeoms(const mjModel& model) { return 1000 + 2 * (model.ngeom + model.nsite); }

}  // namespace

Renderer::Renderer(const mjModel& model, const RenderOptions& options)
    : model_(&model), options_(options) {
  mjv_defaultScene(&scene_);
  mjv_defaultCamera(&camera_);
  mjv_defaultOption(&option_);
  mjr_defaultContext(&context_);

  const std::string size = Size(options.width, options.height);
  if (options.width <= 0 || options.height <= 0) {
    throw RenderError("renderer: image size " + size + " is not positive");
  }
  if (options.msaa_samples < 0) {
    throw RenderError("renderer: msaa_samples " + std::to_string(options.msaa_samples) +
                      " is negative");
  }
  eglBindAPI(EGL_OPENGL_API);
  if (eglGetCurrentContext() == EGL_NO_CONTEXT) {
    throw RenderError(
        "renderer: no EGL OpenGL context is current on this thread (create a "
        "sim::EglContext on this thread first)");
  }
  const std::string offscreen = Size(model.vis.global.offwidth, model.vis.global.offheight);
  if (model.vis.global.offwidth < options.width || model.vis.global.offheight < options.height) {
    throw RenderError("renderer: the model's offscreen buffer is " + offscreen + ", smaller than " +
                      size + "; raise <visual><global offwidth=\"" + std::to_string(options.width) +
                      "\" offheight=\"" + std::to_string(options.height) + "\"/> in the MJCF");
  }

  try {
    // MuJoCo reads the MSAA sample count and the shadow map size from the model when it builds
    // the GL context. The shared model is const, so a private copy carries rsim's settings; the
    // mjrContext keeps no pointer to the model (it copies what it needs into GL objects), so the
    // copy is freed as soon as mjr_makeContext returns.
    ModelPtr copy;
    std::string error;
    auto make = [&] {
      mjModel* raw = mj_copyModel(nullptr, &model);
      copy.reset(raw);
      if (raw == nullptr) return;
      raw->vis.quality.offsamples = options.msaa_samples;
      if (!options.shadows) raw->vis.quality.shadowsize = 0;
      // Flags first: a MuJoCo error half-way leaves partial allocations for the catch to free.
      scene_made_ = true;
      mjv_makeScene(raw, &scene_, MaxGeoms(*raw));
      context_made_ = true;
      mjr_makeContext(raw, &context_, mjFONTSCALE_100);
      mjr_setBuffer(mjFB_OFFSCREEN, &context_);
    };
    if (!Guarded(make, &error)) {
      throw RenderError("renderer: MuJoCo failed to set up rendering at " + size + ": " + error);
    }
    if (copy == nullptr) throw RenderError("renderer: could not copy the model (out of memory)");
    copy.reset();

    if (context_.currentBuffer != mjFB_OFFSCREEN) {
      throw RenderError("renderer: MuJoCo has no offscreen framebuffer on this context");
    }
    const GLenum status = glCheckFramebufferStatus(GL_FRAMEBUFFER);
    if (status != GL_FRAMEBUFFER_COMPLETE) {
      throw RenderError("renderer: the offscreen framebuffer is incomplete (status " + Hex(status) +
                        ") at " + size + " with " + std::to_string(options.msaa_samples) +
                        " MSAA samples");
    }
    if (const int gl_error = mjr_getError(); gl_error != 0) {
      throw RenderError("renderer: OpenGL error " + Hex(static_cast<unsigned>(gl_error)) +
                        " after mjr_makeContext");
    }
    if (context_.offWidth < options.width || context_.offHeight < options.height) {
      throw RenderError("renderer: MuJoCo's offscreen buffer is " +
                        Size(context_.offWidth, context_.offHeight) + ", smaller than " + size);
    }
  } catch (...) {
    if (context_made_) mjr_freeContext(&context_);
    if (scene_made_) mjv_freeScene(&scene_);
    throw;
  }

  row_.resize(static_cast<std::size_t>(options.width) * 3);
  scene_.flags[mjRND_SHADOW] = options.shadows ? 1 : 0;
  scene_.flags[mjRND_REFLECTION] = options.shadows ? 1 : 0;
  camera_.type = mjCAMERA_FIXED;
  camera_.fixedcamid = 0;
}

Renderer::~Renderer() {
  if (context_made_) mjr_freeContext(&context_);
  if (scene_made_) mjv_freeScene(&scene_);
}

std::size_t Renderer::frame_bytes() const {
  return static_cast<std::size_t>(options_.width) * static_cast<std::size_t>(options_.height) * 3;
}

void Renderer::Render(const mjData& data, int camera_id, std::span<std::uint8_t> rgb_out) {
  if (camera_id < 0 || camera_id >= model_->ncam) {
    throw RenderError("renderer: camera id " + std::to_string(camera_id) +
                      " is out of range; the model has " + std::to_string(model_->ncam) +
                      " camera(s)");
  }
  if (rgb_out.size() != frame_bytes()) {
    throw RenderError("renderer: the output buffer holds " + std::to_string(rgb_out.size()) +
                      " bytes; a " + Size(options_.width, options_.height) + " RGB frame needs " +
                      std::to_string(frame_bytes()));
  }
  camera_.fixedcamid = camera_id;
  // mjv_updateScene only uses the data's stack as scratch (restored on return): see renderer.h.
  mjData* scratch_data = const_cast<mjData*>(&data);
  const mjrRect viewport{0, 0, options_.width, options_.height};
  std::uint8_t* const pixels = rgb_out.data();
  std::string error;
  auto draw = [&] {
    mjv_updateScene(model_, scratch_data, &option_, nullptr, &camera_, mjCAT_ALL, &scene_);
    // Another Renderer on this thread's context may have bound its own framebuffer.
    mjr_restoreBuffer(&context_);
    mjr_render(viewport, &scene_, &context_);
    mjr_readPixels(pixels, nullptr, viewport, &context_);
  };
  if (!Guarded(draw, &error)) {
    throw RenderError("renderer: MuJoCo failed to render camera " + std::to_string(camera_id) +
                      ": " + error);
  }
  if (const int gl_error = mjr_getError(); gl_error != 0) {
    throw RenderError("renderer: OpenGL error " + Hex(static_cast<unsigned>(gl_error)) +
                      " while rendering camera " + std::to_string(camera_id));
  }
  // OpenGL returns the bottom row first: flip in place so row 0 is the top of the image, a row
  // at a time through memcpy. (std::swap_ranges here stays a byte loop at -O2.)
  const std::size_t stride = row_.size();
  for (int top = 0, bottom = options_.height - 1; top < bottom; ++top, --bottom) {
    std::uint8_t* const a = pixels + static_cast<std::size_t>(top) * stride;
    std::uint8_t* const b = pixels + static_cast<std::size_t>(bottom) * stride;
    std::memcpy(row_.data(), a, stride);
    std::memcpy(a, b, stride);
    std::memcpy(b, row_.data(), stride);
  }
}

FrameStats AnalyzeFrame(std::span<const std::uint8_t> rgb) {
  if (rgb.size() % 3 != 0) {
    throw RenderError("AnalyzeFrame: " + std::to_string(rgb.size()) +
                      " bytes is not a whole number of RGB pixels");
  }
  FrameStats stats;
  if (rgb.empty()) return stats;
  stats.min = 255;
  stats.max = 0;
  std::uint64_t sum = 0;
  const std::uint8_t r = rgb[0], g = rgb[1], b = rgb[2];
  for (std::size_t i = 0; i < rgb.size(); i += 3) {
    for (std::size_t c = 0; c < 3; ++c) {
      const std::uint8_t v = rgb[i + c];
      stats.min = std::min(stats.min, v);
      stats.max = std::max(stats.max, v);
      sum += v;
    }
    if (rgb[i] != r || rgb[i + 1] != g || rgb[i + 2] != b) stats.constant = false;
  }
  stats.mean = static_cast<double>(sum) / static_cast<double>(rgb.size());
  return stats;
}

}  // namespace rsim::sim
