#include <cstdlib>

#include "sim/camera.h"
#include "tools/commands.h"

namespace tudp::tools {

std::filesystem::path assets_dir() {
  if (const char* env = std::getenv("TUDP_ASSETS"); env != nullptr && *env != '\0') return env;
  return TUDP_ASSETS_DIR;
}

std::string camera_list() {
  std::string out;
  for (const auto& n : sim::rig_camera_names()) out += (out.empty() ? "" : ", ") + n;
  return out;
}

}  // namespace tudp::tools
