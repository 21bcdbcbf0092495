// RLBench's colour list (TASKS.md section 1); variations index it.
#pragma once

#include <array>
#include <string_view>

#include "sim/shape.h"

namespace tudp::tasks {

struct NamedColor {
  std::string_view name;
  sim::Rgba rgba;
};

// the 20 colours in RLBench's order: red, maroon, lime, green, blue, navy, yellow, cyan, magenta,
// silver, gray, orange, olive, purple, teal, azure, violet, rose, black, white.
const std::array<NamedColor, 20>& colors();

}  // namespace tudp::tasks
