#include "tasks/colors.h"

namespace tudp::tasks {

const std::array<NamedColor, 20>& colors() {
  static const std::array<NamedColor, 20> kColors = {{
      {"red", {1.0F, 0.0F, 0.0F, 1.0F}},     {"maroon", {0.5F, 0.0F, 0.0F, 1.0F}},
      {"lime", {0.0F, 1.0F, 0.0F, 1.0F}},    {"green", {0.0F, 0.5F, 0.0F, 1.0F}},
      {"blue", {0.0F, 0.0F, 1.0F, 1.0F}},    {"navy", {0.0F, 0.0F, 0.5F, 1.0F}},
      {"yellow", {1.0F, 1.0F, 0.0F, 1.0F}},  {"cyan", {0.0F, 1.0F, 1.0F, 1.0F}},
      {"magenta", {1.0F, 0.0F, 1.0F, 1.0F}}, {"silver", {0.75F, 0.75F, 0.75F, 1.0F}},
      {"gray", {0.5F, 0.5F, 0.5F, 1.0F}},    {"orange", {1.0F, 0.5F, 0.0F, 1.0F}},
      {"olive", {0.5F, 0.5F, 0.0F, 1.0F}},   {"purple", {0.5F, 0.0F, 0.5F, 1.0F}},
      {"teal", {0.0F, 0.5F, 0.5F, 1.0F}},    {"azure", {0.0F, 0.5F, 1.0F, 1.0F}},
      {"violet", {0.5F, 0.0F, 1.0F, 1.0F}},  {"rose", {1.0F, 0.0F, 0.5F, 1.0F}},
      {"black", {0.0F, 0.0F, 0.0F, 1.0F}},   {"white", {1.0F, 1.0F, 1.0F, 1.0F}},
  }};
  return kColors;
}

}  // namespace tudp::tasks
