#include "sim/egl_context.h"

#include <EGL/egl.h>
#include <EGL/eglext.h>
#include <GL/gl.h>
#include <dlfcn.h>
#include <link.h>

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <map>
#include <mutex>
#include <string_view>
#include <vector>

namespace rsim::sim {
namespace {

std::string Hex(EGLint code) {
  char buffer[16];
  std::snprintf(buffer, sizeof(buffer), "0x%04X", static_cast<unsigned>(code));
  return buffer;
}

const char* EglErrorName(EGLint code) {
  switch (code) {
    case EGL_SUCCESS:
      return "EGL_SUCCESS";
    case EGL_NOT_INITIALIZED:
      return "EGL_NOT_INITIALIZED";
    case EGL_BAD_ACCESS:
      return "EGL_BAD_ACCESS";
    case EGL_BAD_ALLOC:
      return "EGL_BAD_ALLOC";
    case EGL_BAD_ATTRIBUTE:
      return "EGL_BAD_ATTRIBUTE";
    case EGL_BAD_CONFIG:
      return "EGL_BAD_CONFIG";
    case EGL_BAD_CONTEXT:
      return "EGL_BAD_CONTEXT";
    case EGL_BAD_CURRENT_SURFACE:
      return "EGL_BAD_CURRENT_SURFACE";
    case EGL_BAD_DISPLAY:
      return "EGL_BAD_DISPLAY";
    case EGL_BAD_MATCH:
      return "EGL_BAD_MATCH";
    case EGL_BAD_NATIVE_PIXMAP:
      return "EGL_BAD_NATIVE_PIXMAP";
    case EGL_BAD_NATIVE_WINDOW:
      return "EGL_BAD_NATIVE_WINDOW";
    case EGL_BAD_PARAMETER:
      return "EGL_BAD_PARAMETER";
    case EGL_BAD_SURFACE:
      return "EGL_BAD_SURFACE";
    case EGL_CONTEXT_LOST:
      return "EGL_CONTEXT_LOST";
    case EGL_BAD_DEVICE_EXT:
      return "EGL_BAD_DEVICE_EXT";
    default:
      return "unknown";
  }
}

// "<what> failed: EGL error 0x3001 (EGL_NOT_INITIALIZED)", reading (and clearing) eglGetError().
std::string EglFailure(std::string_view what) {
  const EGLint code = eglGetError();
  return std::string(what) + " failed: EGL error " + Hex(code) + " (" + EglErrorName(code) + ")";
}

// True if the space-separated extension list `list` contains `name` as a whole word.
bool HasExtension(const char* list, std::string_view name) {
  if (list == nullptr) return false;
  std::string_view rest(list);
  while (!rest.empty()) {
    const std::size_t end = std::min(rest.find(' '), rest.size());
    if (rest.substr(0, end) == name) return true;
    rest.remove_prefix(std::min(end + 1, rest.size()));
  }
  return false;
}

// The EGL extension functions rsim uses, loaded once through eglGetProcAddress. Any may be null.
struct EglExtensions {
  PFNEGLQUERYDEVICESEXTPROC query_devices = nullptr;
  PFNEGLQUERYDEVICESTRINGEXTPROC query_device_string = nullptr;
  PFNEGLGETPLATFORMDISPLAYEXTPROC get_platform_display = nullptr;
  bool device_enumeration = false;  // EGL_EXT_device_enumeration (or _base) + platform_device
  bool surfaceless = false;         // EGL_MESA_platform_surfaceless
  std::string client_extensions;
};

template <typename Fn>
Fn LoadProc(const char* name) {
  return reinterpret_cast<Fn>(eglGetProcAddress(name));
}

const EglExtensions& Extensions() {
  static const EglExtensions extensions = [] {
    EglExtensions e;
    const char* client = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
    if (client == nullptr) {
      eglGetError();  // EGL_BAD_DISPLAY: no client extensions at all
      return e;
    }
    e.client_extensions = client;
    const bool platform_base = HasExtension(client, "EGL_EXT_platform_base");
    if (platform_base) {
      e.get_platform_display =
          LoadProc<PFNEGLGETPLATFORMDISPLAYEXTPROC>("eglGetPlatformDisplayEXT");
    }
    if (HasExtension(client, "EGL_EXT_device_enumeration") ||
        HasExtension(client, "EGL_EXT_device_base")) {
      e.query_devices = LoadProc<PFNEGLQUERYDEVICESEXTPROC>("eglQueryDevicesEXT");
      e.query_device_string = LoadProc<PFNEGLQUERYDEVICESTRINGEXTPROC>("eglQueryDeviceStringEXT");
    }
    e.device_enumeration = e.get_platform_display != nullptr && e.query_devices != nullptr &&
                           e.query_device_string != nullptr &&
                           HasExtension(client, "EGL_EXT_platform_device");
    e.surfaceless =
        e.get_platform_display != nullptr && HasExtension(client, "EGL_MESA_platform_surfaceless");
    return e;
  }();
  return extensions;
}

// eglInitialize / eglTerminate are not reference-counted and a display handle is shared by
// everyone who opens the same device, so rsim counts its users: the first initialises, the last
// terminates.
std::mutex& DisplayMutex() {
  static std::mutex mutex;
  return mutex;
}
std::map<EGLDisplay, int>& DisplayUsers() {
  static std::map<EGLDisplay, int> users;
  return users;
}

// Throws RenderError if eglInitialize fails.
void AcquireDisplay(EGLDisplay display, const std::string& platform) {
  std::lock_guard<std::mutex> lock(DisplayMutex());
  int& users = DisplayUsers()[display];
  if (users == 0) {
    EGLint major = 0;
    EGLint minor = 0;
    if (eglInitialize(display, &major, &minor) != EGL_TRUE) {
      DisplayUsers().erase(display);
      throw RenderError(EglFailure("eglInitialize (" + platform + ")"));
    }
  }
  ++users;
}

void ReleaseDisplay(EGLDisplay display) {
  std::lock_guard<std::mutex> lock(DisplayMutex());
  auto it = DisplayUsers().find(display);
  if (it == DisplayUsers().end()) return;
  if (--it->second == 0) {
    eglTerminate(display);
    DisplayUsers().erase(it);
  }
}

#if defined(__SANITIZE_ADDRESS__)
#define RSIM_PIN_GL_MODULES 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define RSIM_PIN_GL_MODULES 1
#endif
#endif

// LeakSanitizer reports at exit, after the last eglTerminate has dlclose'd Mesa's driver, so the
// driver's own allocations read "<unknown module>" and tests/sanitizers/lsan.supp cannot name
// them. ASan builds therefore keep every module loaded so far mapped for the life of the process
// (RTLD_NOLOAD | RTLD_NODELETE loads nothing new). Other builds do nothing.
void PinLoadedModulesForLeakReports() {
#if defined(RSIM_PIN_GL_MODULES)
  dl_iterate_phdr(
      [](dl_phdr_info* info, size_t, void*) {
        if (info->dlpi_name != nullptr && info->dlpi_name[0] != '\0') {
          dlopen(info->dlpi_name, RTLD_NOW | RTLD_NOLOAD | RTLD_NODELETE);
        }
        return 0;
      },
      nullptr);
#endif
}

std::string GlString(GLenum name) {
  const GLubyte* text = glGetString(name);
  return text != nullptr ? reinterpret_cast<const char*>(text) : "";
}

struct DeviceInfo {
  EGLDeviceEXT device = nullptr;
  int index = 0;
  bool software = false;
  std::string description;  // "#0 (EGL_NV_device_cuda, /dev/dri/card0)"
};

// Every EGL device (EGL_EXT_device_enumeration). Empty if the extension is missing.
std::vector<DeviceInfo> EnumerateDevices() {
  const EglExtensions& ext = Extensions();
  std::vector<DeviceInfo> out;
  if (!ext.device_enumeration) return out;
  EGLint count = 0;
  if (ext.query_devices(0, nullptr, &count) != EGL_TRUE || count <= 0) {
    eglGetError();
    return out;
  }
  std::vector<EGLDeviceEXT> devices(static_cast<std::size_t>(count));
  if (ext.query_devices(count, devices.data(), &count) != EGL_TRUE) {
    eglGetError();
    return out;
  }
  for (EGLint i = 0; i < count; ++i) {
    DeviceInfo info;
    info.device = devices[static_cast<std::size_t>(i)];
    info.index = i;
    const char* extensions = ext.query_device_string(info.device, EGL_EXTENSIONS);
    if (extensions == nullptr) eglGetError();
    info.software = HasExtension(extensions, "EGL_MESA_device_software");
    std::string detail =
        extensions != nullptr && *extensions != '\0' ? extensions : "no extensions";
    if (HasExtension(extensions, "EGL_EXT_device_drm")) {
      const char* file = ext.query_device_string(info.device, EGL_DRM_DEVICE_FILE_EXT);
      if (file != nullptr) detail += std::string(", ") + file;
    }
    info.description =
        "#" + std::to_string(i) + (info.software ? " software" : "") + " (" + detail + ")";
    out.push_back(std::move(info));
  }
  return out;
}

std::string ListDevices(const std::vector<DeviceInfo>& devices) {
  std::string text = std::to_string(devices.size()) + " EGL device(s)";
  for (std::size_t i = 0; i < devices.size(); ++i) {
    text += (i == 0 ? ": " : "; ") + devices[i].description;
  }
  return text;
}

}  // namespace

// Builds an EglContext on an opened (not yet initialised) display. Friend of EglContext.
class EglContextBuilder {
 public:
  // Throws RenderError naming `platform` and the EGL error code.
  static std::unique_ptr<EglContext> Build(EGLDisplay display, const std::string& platform) {
    if (display == EGL_NO_DISPLAY) {
      throw RenderError(EglFailure("eglGetPlatformDisplayEXT (" + platform + ")"));
    }
    AcquireDisplay(display, platform);
    std::unique_ptr<EglContext> context(new EglContext());
    context->display_ = display;  // from here on the destructor releases the display
    context->platform_ = platform;

    if (eglBindAPI(EGL_OPENGL_API) != EGL_TRUE) {
      throw RenderError(EglFailure("eglBindAPI(EGL_OPENGL_API) (" + platform + ")"));
    }
    const char* display_extensions = eglQueryString(display, EGL_EXTENSIONS);
    if (!HasExtension(display_extensions, "EGL_KHR_surfaceless_context")) {
      throw RenderError(platform + ": the EGL display lacks EGL_KHR_surfaceless_context");
    }
    // No window and no pbuffer: ask for an OpenGL-renderable configuration, preferring one that
    // also supports pbuffers (the common case), else any surface type.
    EGLConfig config = nullptr;
    EGLint num_configs = 0;
    for (const EGLint surface_type : {EGL_PBUFFER_BIT, 0}) {
      const EGLint attributes[] = {EGL_RED_SIZE,
                                   8,
                                   EGL_GREEN_SIZE,
                                   8,
                                   EGL_BLUE_SIZE,
                                   8,
                                   EGL_RENDERABLE_TYPE,
                                   EGL_OPENGL_BIT,
                                   EGL_SURFACE_TYPE,
                                   surface_type,
                                   EGL_NONE};
      if (eglChooseConfig(display, attributes, &config, 1, &num_configs) != EGL_TRUE) {
        throw RenderError(EglFailure("eglChooseConfig (" + platform + ")"));
      }
      if (num_configs > 0) break;
    }
    if (num_configs < 1) {
      throw RenderError(platform + ": no EGL configuration renders desktop OpenGL with 8-bit RGB");
    }
    EGLContext handle = eglCreateContext(display, config, EGL_NO_CONTEXT, nullptr);
    if (handle == EGL_NO_CONTEXT) {
      throw RenderError(EglFailure("eglCreateContext (" + platform + ")"));
    }
    context->context_ = handle;
    context->MakeCurrent();
    PinLoadedModulesForLeakReports();  // the driver is loaded once a context is current
    context->gl_renderer_ = GlString(GL_RENDERER);
    context->gl_vendor_ = GlString(GL_VENDOR);
    context->gl_version_ = GlString(GL_VERSION);
    if (context->gl_renderer_.empty()) {
      throw RenderError(platform +
                        ": glGetString(GL_RENDERER) returned nothing with the context current "
                        "(is libOpenGL from glvnd loaded?)");
    }
    context->is_gpu_ = !IsSoftwareRenderer(context->gl_renderer_);
    return context;
  }

  static std::unique_ptr<EglContext> OnDevice(const DeviceInfo& device) {
    const std::string platform = "EGL device " + device.description;
    EGLDisplay display =
        Extensions().get_platform_display(EGL_PLATFORM_DEVICE_EXT, device.device, nullptr);
    return Build(display, platform);
  }

  // Throws RenderError if the platform is missing or fails.
  static std::unique_ptr<EglContext> Surfaceless() {
    const EglExtensions& ext = Extensions();
    if (!ext.surfaceless) {
      throw RenderError(
          "Mesa surfaceless: EGL_MESA_platform_surfaceless is not among the EGL client "
          "extensions (is Mesa's libEGL_mesa installed?): " +
          (ext.client_extensions.empty() ? std::string("none") : ext.client_extensions));
    }
    EGLDisplay display =
        ext.get_platform_display(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
    return Build(display, "Mesa surfaceless");
  }

  // The first hardware device that gives a hardware GL_RENDERER. Null if none; `*found`
  // describes what was tried.
  static std::unique_ptr<EglContext> FirstGpu(std::string* found) {
    if (!Extensions().device_enumeration) {
      *found =
          "EGL_EXT_device_enumeration / EGL_EXT_platform_device are not among the EGL client "
          "extensions";
      return nullptr;
    }
    const std::vector<DeviceInfo> devices = EnumerateDevices();
    *found = ListDevices(devices);
    for (const DeviceInfo& device : devices) {
      if (device.software) continue;
      try {
        std::unique_ptr<EglContext> context = OnDevice(device);
        if (context->is_gpu()) return context;
        *found +=
            "; " + device.description + " renders with software (" + context->gl_renderer() + ")";
      } catch (const RenderError& e) {
        *found += std::string("; ") + e.what();
      }
    }
    return nullptr;
  }

  static std::unique_ptr<EglContext> FirstSoftwareDevice(std::string* found) {
    const std::vector<DeviceInfo> devices = EnumerateDevices();
    *found = ListDevices(devices);
    for (const DeviceInfo& device : devices) {
      if (!device.software) continue;
      std::unique_ptr<EglContext> context = OnDevice(device);
      if (!context->is_gpu()) return context;
    }
    return nullptr;
  }
};

const char* ToString(RendererChoice choice) {
  switch (choice) {
    case RendererChoice::kAuto:
      return "auto";
    case RendererChoice::kGpu:
      return "gpu";
    case RendererChoice::kCpu:
      return "cpu";
  }
  return "unknown";
}

bool IsSoftwareRenderer(const std::string& gl_renderer) {
  std::string lower = gl_renderer;
  std::transform(lower.begin(), lower.end(), lower.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  for (const char* name :
       {"llvmpipe", "softpipe", "swrast", "swiftshader", "software rasterizer"}) {
    if (lower.find(name) != std::string::npos) return true;
  }
  return false;
}

std::string MesaVersion(const std::string& gl_version) {
  const std::size_t at = gl_version.find("Mesa ");
  if (at == std::string::npos) {
    return gl_version.starts_with("none") ? gl_version : "none (" + gl_version + ")";
  }
  const std::size_t begin = at + 5;
  const std::size_t end = gl_version.find_first_of(" (", begin);
  return gl_version.substr(begin, end == std::string::npos ? std::string::npos : end - begin);
}

std::unique_ptr<EglContext> EglContext::Create(RendererChoice choice) {
  switch (choice) {
    case RendererChoice::kGpu: {
      std::string found;
      if (auto context = EglContextBuilder::FirstGpu(&found)) return context;
      throw RenderError("EGL renderer 'gpu': no GPU device: " + found);
    }
    case RendererChoice::kCpu: {
      std::string surfaceless_problem;
      try {
        auto context = EglContextBuilder::Surfaceless();
        if (!context->is_gpu()) return context;
        surfaceless_problem =
            "Mesa surfaceless renders on hardware (" + context->gl_renderer() + ")";
      } catch (const RenderError& e) {
        surfaceless_problem = e.what();
      }
      std::string found;
      if (auto context = EglContextBuilder::FirstSoftwareDevice(&found)) return context;
      throw RenderError("EGL renderer 'cpu': no software renderer: " + surfaceless_problem +
                        "; and no Mesa software EGL device among " + found);
    }
    case RendererChoice::kAuto:
      break;
  }
  std::string found;
  if (auto context = EglContextBuilder::FirstGpu(&found)) return context;
  try {
    return EglContextBuilder::Surfaceless();
  } catch (const RenderError& e) {
    throw RenderError(std::string("EGL renderer 'auto': no GPU device (") + found +
                      ") and no software fallback: " + e.what());
  }
}

EglContext::~EglContext() {
  if (display_ == nullptr) return;
  if (context_ != nullptr) {
    eglBindAPI(EGL_OPENGL_API);
    if (eglGetCurrentContext() == context_) {
      eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
    }
    eglDestroyContext(display_, context_);
  }
  ReleaseDisplay(display_);
}

void EglContext::MakeCurrent() {
  if (eglBindAPI(EGL_OPENGL_API) != EGL_TRUE) {
    throw RenderError(EglFailure("eglBindAPI(EGL_OPENGL_API) (" + platform_ + ")"));
  }
  if (eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, context_) != EGL_TRUE) {
    throw RenderError(EglFailure("eglMakeCurrent (" + platform_ + ")"));
  }
}

bool EglContext::IsCurrent() const { return eglGetCurrentContext() == context_; }

}  // namespace rsim::sim
