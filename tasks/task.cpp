#include "tasks/task.h"

namespace tudp::tasks {

std::string fill(const std::string& templ, const std::string& word) {
  std::string out = templ;
  for (auto pos = out.find("{}"); pos != std::string::npos; pos = out.find("{}", pos + word.size())) {
    out.replace(pos, 2, word);
  }
  return out;
}

std::vector<std::string> fill_all(const std::vector<std::string>& templates, const std::string& word) {
  std::vector<std::string> out;
  out.reserve(templates.size());
  for (const std::string& t : templates) out.push_back(fill(t, word));
  return out;
}

}  // namespace tudp::tasks
