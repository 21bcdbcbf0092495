#include "tools/egl_env.h"

#include <cstdlib>
#include <sstream>
#include <string>

#include "sim/error.h"

namespace tudp::tools {

sim::EglOptions egl_options_from_env() {
  sim::EglOptions options;
  if (const char* lib = std::getenv("TUDP_EGL_LIBRARY"); lib != nullptr && *lib != '\0')
    options.library = lib;
  const char* list = std::getenv("TUDP_EGL_PLATFORMS");
  if (list == nullptr || *list == '\0') return options;
  options.platforms.clear();
  if (std::string(list) == "none") return options;
  // each comma-separated name in order
  std::istringstream in(list);
  std::string name;
  while (std::getline(in, name, ',')) {
    if (name == "device") {
      options.platforms.push_back(sim::EglPlatform::kDevice);
    } else if (name == "surfaceless") {
      options.platforms.push_back(sim::EglPlatform::kSurfaceless);
    } else {
      throw InputError("TUDP_EGL_PLATFORMS='" + std::string(list) + "': unknown platform '" + name +
                       "' (expected a comma-separated list of device, surfaceless, or none)");
    }
  }
  return options;
}

std::string egl_env_note() {
  std::string note;
  for (const char* name : {"TUDP_EGL_PLATFORMS", "TUDP_EGL_LIBRARY"}) {
    const char* v = std::getenv(name);
    if (v == nullptr || *v == '\0') continue;
    note += (note.empty() ? "" : ", ") + std::string(name) + "=" + v;
  }
  return note;
}

}  // namespace tudp::tools
