// A headless OpenGL 4.5 core context through EGL, never through a display server: EGL's device
// platform first (a GPU driver or Mesa's llvmpipe software device), then Mesa's surfaceless platform.
// eglGetDisplay(EGL_DEFAULT_DISPLAY) is never used (on Debian's Mesa it tries X11 and fails without a
// display). One context per thread of rendering; it renders into framebuffer objects only.
#pragma once

#include <memory>
#include <string>
#include <vector>

namespace tudp::sim {

enum class EglPlatform { kDevice, kSurfaceless };

struct EglOptions {
  // tried in order; the first that gives a GL 4.5 core context wins
  std::vector<EglPlatform> platforms = {EglPlatform::kDevice, EglPlatform::kSurfaceless};
  // the EGL library to load; empty = libEGL.so.1 (a test points it at a missing library)
  std::string library;
};

struct EglInfo {
  std::string platform;     // "device" or "surfaceless"
  std::string egl_vendor;   // EGL_VENDOR
  std::string egl_version;  // EGL_VERSION
  std::string gl_vendor;    // GL_VENDOR
  std::string gl_renderer;  // GL_RENDERER, e.g. "llvmpipe (LLVM 15.0.6, 256 bits)"
  std::string gl_version;   // GL_VERSION
  int devices = 0;          // EGL devices seen by the device platform
};

class EglContext {
 public:
  // Creates a context and makes it current on the calling thread. Throws InputError that lists every
  // platform tried, why each failed, and which Debian packages provide a working EGL.
  static std::unique_ptr<EglContext> create(const EglOptions& options = {});
  ~EglContext();
  EglContext(const EglContext&) = delete;
  EglContext& operator=(const EglContext&) = delete;

  void make_current();
  const EglInfo& info() const { return info_; }

 private:
  EglContext() = default;
  struct Handles;
  std::unique_ptr<Handles> handles_;
  EglInfo info_;
};

}  // namespace tudp::sim
