// Where the tests find the project's assets: $TUDP_ASSETS when set, else the source tree.
#pragma once

#include <cstdlib>
#include <filesystem>

namespace tudp::testing {

inline std::filesystem::path assets_dir() {
  if (const char* env = std::getenv("TUDP_ASSETS")) return env;
  return std::filesystem::path(TUDP_SOURCE_DIR) / "assets";
}
inline std::filesystem::path panda_urdf() {
  return assets_dir() / "panda" / "panda.urdf";
}

}  // namespace tudp::testing
