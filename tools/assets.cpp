#include <cstdlib>

#include "tools/commands.h"

namespace tudp::tools {

std::filesystem::path assets_dir() {
  if (const char* env = std::getenv("TUDP_ASSETS"); env != nullptr && *env != '\0') return env;
  return TUDP_ASSETS_DIR;
}

}  // namespace tudp::tools
