#include "sim/error.h"

#include <cstdio>
#include <cstdlib>

namespace tudp::detail {

void demand_failed(const char* condition, const char* file, int line, const std::string& message) {
  std::fprintf(stderr, "tudp-bench: internal error at %s:%d: %s (%s)\n", file, line, message.c_str(),
               condition);
  std::fflush(stderr);
  std::abort();
}

}  // namespace tudp::detail
