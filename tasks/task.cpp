#include "tasks/task.h"

namespace tudp::tasks {

std::string fill(const std::string& templ, const std::string& word) {
  std::string out = templ;
  for (auto pos = out.find("{}"); pos != std::string::npos; pos = out.find("{}", pos + word.size())) {
    out.replace(pos, 2, word);
  }
  return out;
}

}  // namespace tudp::tasks
