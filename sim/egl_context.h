#pragma once

// A headless OpenGL context through EGL: an NVIDIA (or other hardware) EGL device where one is
// present, else Mesa's surfaceless platform, which renders on the CPU with llvmpipe. No window,
// no pbuffer: MuJoCo renders into its own offscreen framebuffer (sim/renderer.h).
//
// Threads: an OpenGL context is current on at most one thread at a time, and every GL call
// (mjr_*, Renderer) goes to the context current on the calling thread. An EglContext belongs to
// one thread: create it, render with it and destroy it there. Each worker thread that renders
// makes its own EglContext (and its own Renderer); MakeCurrent() moves a context to another
// thread only once the old thread no longer uses it.

#include <memory>
#include <string>

#include "core/error.h"

namespace rsim::sim {

// Headless rendering could not be set up (no EGL display, no context, no GPU when one was
// required, an offscreen buffer too small, ...). Every message from EGL carries the EGL error
// code in hex, e.g. "eglInitialize failed: EGL error 0x3001 (EGL_NOT_INITIALIZED)".
class RenderError : public Error {
 public:
  using Error::Error;
};

enum class RendererChoice {
  kAuto,  // a hardware EGL device if there is one, else Mesa surfaceless (llvmpipe)
  kGpu,   // a hardware EGL device, or RenderError
  kCpu,   // Mesa's software renderer (llvmpipe), even where a GPU is present
};

// "auto", "gpu", "cpu".
const char* ToString(RendererChoice choice);

class EglContext {
 public:
  // Opens an EGL display for `choice`, binds the desktop OpenGL API, creates a context with no
  // surface and makes it current on the calling thread. Throws RenderError:
  //   - kGpu: when no EGL device other than a software one exists (the message lists the
  //     devices found, e.g. "no GPU device: 1 EGL device(s): #0 software
  //     (EGL_MESA_device_software)");
  //   - kCpu: when Mesa's surfaceless platform is missing or gives a hardware renderer and no
  //     Mesa software device exists;
  //   - kAuto: when neither a hardware device nor Mesa surfaceless gives a context (the message
  //     holds both reasons);
  //   - any choice: when an EGL call fails (with the EGL error code in hex).
  static std::unique_ptr<EglContext> Create(RendererChoice choice);

  // Releases the context from this thread if it is current here, destroys it, and terminates
  // the EGL display once no other EglContext in the process uses it (EGL displays are shared
  // per device and eglTerminate is not reference-counted, so rsim counts for it). Never throws.
  ~EglContext();

  EglContext(const EglContext&) = delete;
  EglContext& operator=(const EglContext&) = delete;

  // Makes this context current on the calling thread (it must not be current on another one).
  // Throws RenderError with the EGL error code if eglMakeCurrent fails.
  void MakeCurrent();
  // True if this context is the one current on the calling thread (several contexts may take
  // turns on one thread: each renderer makes its own current before it draws).
  bool IsCurrent() const;

  // glGetString(GL_RENDERER / GL_VENDOR / GL_VERSION), read at creation, e.g.
  // "llvmpipe (LLVM 15.0.6, 256 bits)", "Mesa", "4.5 (Compatibility Profile) Mesa 22.3.6".
  const std::string& gl_renderer() const { return gl_renderer_; }
  const std::string& gl_vendor() const { return gl_vendor_; }
  const std::string& gl_version() const { return gl_version_; }
  // False for a software renderer (llvmpipe, softpipe, swrast, SwiftShader).
  bool is_gpu() const { return is_gpu_; }
  // How the display was opened: "EGL device #0 (EGL_NV_device_cuda)", "Mesa surfaceless", ...
  const std::string& platform() const { return platform_; }

 private:
  EglContext() = default;

  void* display_ = nullptr;  // EGLDisplay
  void* context_ = nullptr;  // EGLContext
  std::string gl_renderer_;
  std::string gl_vendor_;
  std::string gl_version_;
  std::string platform_;
  bool is_gpu_ = false;

  friend class EglContextBuilder;
};

// True if a GL_RENDERER string names a software rasteriser (llvmpipe, softpipe, swrast,
// SwiftShader).
bool IsSoftwareRenderer(const std::string& gl_renderer);

// Mesa's version from a GL_VERSION string ("4.5 (Core Profile) Mesa 22.3.6" gives "22.3.6"), or
// "none (<gl_version>)" when the string names no Mesa (a vendor driver); a gl_version that
// already says "none (...)" (no context was made) comes back as it is.
std::string MesaVersion(const std::string& gl_version);

}  // namespace rsim::sim
