#include "sim/egl_context.h"

#define EGL_EGLEXT_PROTOTYPES 0
#include <EGL/egl.h>
#include <EGL/eglext.h>
#include <GL/gl.h>
#include <dlfcn.h>

#include <cstdlib>
#include <optional>
#include <sstream>

#include "sim/error.h"

namespace tudp::sim {
namespace {

// EGL is loaded at run time, so a machine without it gets a clear message instead of a loader error
struct EglApi {
  void* lib = nullptr;
  PFNEGLGETPROCADDRESSPROC GetProcAddress = nullptr;
  PFNEGLINITIALIZEPROC Initialize = nullptr;
  PFNEGLQUERYSTRINGPROC QueryString = nullptr;
  PFNEGLBINDAPIPROC BindAPI = nullptr;
  PFNEGLCHOOSECONFIGPROC ChooseConfig = nullptr;
  PFNEGLCREATECONTEXTPROC CreateContext = nullptr;
  PFNEGLDESTROYCONTEXTPROC DestroyContext = nullptr;
  PFNEGLMAKECURRENTPROC MakeCurrent = nullptr;
  PFNEGLGETERRORPROC GetError = nullptr;
  PFNEGLQUERYDEVICESEXTPROC QueryDevicesEXT = nullptr;
  PFNEGLGETPLATFORMDISPLAYEXTPROC GetPlatformDisplayEXT = nullptr;
};

std::string egl_error_name(EGLint e) {
  switch (e) {
    case EGL_SUCCESS:
      return "EGL_SUCCESS";
    case EGL_NOT_INITIALIZED:
      return "EGL_NOT_INITIALIZED";
    case EGL_BAD_ALLOC:
      return "EGL_BAD_ALLOC";
    case EGL_BAD_CONFIG:
      return "EGL_BAD_CONFIG";
    case EGL_BAD_CONTEXT:
      return "EGL_BAD_CONTEXT";
    case EGL_BAD_DISPLAY:
      return "EGL_BAD_DISPLAY";
    case EGL_BAD_MATCH:
      return "EGL_BAD_MATCH";
    case EGL_BAD_PARAMETER:
      return "EGL_BAD_PARAMETER";
    case EGL_BAD_ATTRIBUTE:
      return "EGL_BAD_ATTRIBUTE";
    default: {
      std::ostringstream s;
      s << "EGL error 0x" << std::hex << e;
      return s.str();
    }
  }
}

const char* kFix =
    "headless rendering needs EGL with OpenGL 4.5: on Debian install libegl1 libegl-mesa0 libgl1-mesa-dri "
    "(Mesa's llvmpipe software renderer, no GPU or display needed), or a GPU driver that provides EGL";

}  // namespace

struct EglContext::Handles {
  EglApi api;
  EGLDisplay display = EGL_NO_DISPLAY;
  EGLContext context = EGL_NO_CONTEXT;
};

namespace {

// libEGL loaded and the entry points looked up (the extensions' may be null)
void load_api(EglApi& api, const std::string& lib_name) {
  api.lib = dlopen(lib_name.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (api.lib == nullptr) {
    throw InputError("no EGL: could not load " + lib_name + " (" + dlerror() + "); " + kFix);
  }
  api.GetProcAddress = reinterpret_cast<PFNEGLGETPROCADDRESSPROC>(dlsym(api.lib, "eglGetProcAddress"));
  if (api.GetProcAddress == nullptr) throw InputError(lib_name + " has no eglGetProcAddress; " + kFix);
  auto load = [&](auto& fn, const char* name) {
    fn = reinterpret_cast<std::remove_reference_t<decltype(fn)>>(api.GetProcAddress(name));
  };
  load(api.Initialize, "eglInitialize");
  load(api.QueryString, "eglQueryString");
  load(api.BindAPI, "eglBindAPI");
  load(api.ChooseConfig, "eglChooseConfig");
  load(api.CreateContext, "eglCreateContext");
  load(api.DestroyContext, "eglDestroyContext");
  load(api.MakeCurrent, "eglMakeCurrent");
  load(api.GetError, "eglGetError");
  load(api.QueryDevicesEXT, "eglQueryDevicesEXT");
  load(api.GetPlatformDisplayEXT, "eglGetPlatformDisplayEXT");
}

struct Opened {
  EGLDisplay display = EGL_NO_DISPLAY;
  EGLContext context = EGL_NO_CONTEXT;
  int devices = 0;
};

// an initialised display of `platform` (its first device for kDevice), or why there is none
EGLDisplay open_display(const EglApi& api, EglPlatform platform, int* devices, std::string* why) {
  if (api.GetPlatformDisplayEXT == nullptr) {
    *why = "eglGetPlatformDisplayEXT is missing";
    return EGL_NO_DISPLAY;
  }
  EGLDisplay display = EGL_NO_DISPLAY;
  if (platform == EglPlatform::kDevice) {
    if (api.QueryDevicesEXT == nullptr) {
      *why = "EGL_EXT_device_enumeration is missing";
      return EGL_NO_DISPLAY;
    }
    EGLDeviceEXT list[16];
    EGLint n = 0;
    if (!api.QueryDevicesEXT(16, list, &n) || n == 0) {
      *why = "no EGL devices";
      return EGL_NO_DISPLAY;
    }
    *devices = n;
    display = api.GetPlatformDisplayEXT(EGL_PLATFORM_DEVICE_EXT, list[0], nullptr);
  } else {
    display = api.GetPlatformDisplayEXT(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
  }
  EGLint major = 0, minor = 0;
  if (display == EGL_NO_DISPLAY || !api.Initialize(display, &major, &minor)) {
    *why = "no display (" + egl_error_name(api.GetError()) + ")";
    return EGL_NO_DISPLAY;
  }
  return display;
}

// an OpenGL 4.5 core context of `platform`, current without a surface; nothing (and why) if none
std::optional<Opened> open_context(const EglApi& api, EglPlatform platform, std::string* why) {
  Opened o;
  o.display = open_display(api, platform, &o.devices, why);
  if (o.display == EGL_NO_DISPLAY) return std::nullopt;
  const EGLint config_attribs[] = {EGL_SURFACE_TYPE, EGL_PBUFFER_BIT, EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT,
                                   EGL_NONE};
  EGLConfig config = nullptr;
  EGLint num_configs = 0;
  if (!api.BindAPI(EGL_OPENGL_API) ||
      !api.ChooseConfig(o.display, config_attribs, &config, 1, &num_configs) || num_configs == 0) {
    *why = "no OpenGL config (" + egl_error_name(api.GetError()) + ")";
    return std::nullopt;
  }
  const EGLint context_attribs[] = {EGL_CONTEXT_MAJOR_VERSION,
                                    4,
                                    EGL_CONTEXT_MINOR_VERSION,
                                    5,
                                    EGL_CONTEXT_OPENGL_PROFILE_MASK,
                                    EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT,
                                    EGL_NONE};
  o.context = api.CreateContext(o.display, config, EGL_NO_CONTEXT, context_attribs);
  if (o.context == EGL_NO_CONTEXT) {
    *why = "no OpenGL 4.5 core context (" + egl_error_name(api.GetError()) + ")";
    return std::nullopt;
  }
  if (!api.MakeCurrent(o.display, EGL_NO_SURFACE, EGL_NO_SURFACE, o.context)) {
    *why = "cannot make the context current without a surface (" + egl_error_name(api.GetError()) + ")";
    api.DestroyContext(o.display, o.context);
    return std::nullopt;
  }
  return o;
}

std::string gl_string(GLenum name) {
  const auto* s = reinterpret_cast<const char*>(glGetString(name));
  return std::string(s ? s : "");
}

}  // namespace

std::unique_ptr<EglContext> EglContext::create(const EglOptions& options) {
  auto handles = std::make_unique<Handles>();
  EglApi& api = handles->api;
  load_api(api, options.library.empty() ? "libEGL.so.1" : options.library);
  std::vector<std::string> tried;
  auto context = std::unique_ptr<EglContext>(new EglContext());
  for (EglPlatform platform : options.platforms) {
    const std::string pname = platform == EglPlatform::kDevice ? "device" : "surfaceless";
    std::string why;
    const std::optional<Opened> opened = open_context(api, platform, &why);
    if (!opened) {
      tried.push_back("EGL " + pname + " platform: " + why);
      continue;
    }
    handles->display = opened->display;
    handles->context = opened->context;
    EglInfo& info = context->info_;
    info.platform = pname;
    info.devices = opened->devices;
    const char* v = api.QueryString(opened->display, EGL_VENDOR);
    info.egl_vendor = v ? v : "";
    v = api.QueryString(opened->display, EGL_VERSION);
    info.egl_version = v ? v : "";
    info.gl_vendor = gl_string(GL_VENDOR);
    info.gl_renderer = gl_string(GL_RENDERER);
    info.gl_version = gl_string(GL_VERSION);
    context->handles_ = std::move(handles);
    return context;
  }
  std::string message = "no headless OpenGL 4.5 context could be made. Tried:";
  for (const auto& t : tried) message += "\n  - " + t;
  if (tried.empty()) message += " nothing (no platforms were given)";
  throw InputError(message + "\n" + kFix);
}

EglContext::~EglContext() {
  if (!handles_) return;
  auto& api = handles_->api;
  if (handles_->display != EGL_NO_DISPLAY) {
    api.MakeCurrent(handles_->display, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
    // the display is shared by every context of the process: it is never terminated
    if (handles_->context != EGL_NO_CONTEXT) api.DestroyContext(handles_->display, handles_->context);
  }
}

void EglContext::make_current() {
  auto& api = handles_->api;
  TUDP_DEMAND(api.MakeCurrent(handles_->display, EGL_NO_SURFACE, EGL_NO_SURFACE, handles_->context),
              "eglMakeCurrent failed for an existing context");
}

}  // namespace tudp::sim
