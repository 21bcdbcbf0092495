#include <cstdlib>

#include "tools/commands.h"

namespace tudp::tools {

std::filesystem::path assets_dir() {
  namespace fs = std::filesystem;
  if (const char* env = std::getenv("TUDP_ASSETS"); env != nullptr && *env != '\0') return env;
  // installed (cmake --install): PREFIX/bin/tudp-bench beside PREFIX/share/tudp-bench/assets
  std::error_code ec;
  const fs::path self = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    const fs::path installed = self.parent_path().parent_path() / TUDP_INSTALL_ASSETS_DIR;
    if (fs::exists(installed / "panda" / "panda.urdf", ec)) return installed;
  }
  return TUDP_ASSETS_DIR;  // the source tree this binary was built from
}

std::filesystem::path panda_urdf() {
  return assets_dir() / "panda" / "panda.urdf";
}

}  // namespace tudp::tools
