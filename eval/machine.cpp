#include "eval/machine.h"

#include <sys/utsname.h>

#include <fstream>
#include <sstream>
#include <thread>

namespace tudp::eval {
namespace {

std::string value_after(const std::string& file, const std::string& key, char sep) {
  std::ifstream in(file);
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind(key, 0) != 0) continue;
    const auto pos = line.find(sep);
    if (pos == std::string::npos) continue;
    std::string v = line.substr(pos + 1);
    while (!v.empty() && (v.front() == ' ' || v.front() == '\t' || v.front() == '"')) v.erase(v.begin());
    while (!v.empty() && (v.back() == ' ' || v.back() == '"')) v.pop_back();
    return v;
  }
  return "unknown";
}

}  // namespace

Machine describe_machine() {
  Machine m;
  m.cpu = value_after("/proc/cpuinfo", "model name", ':');
  m.cores = static_cast<int>(std::thread::hardware_concurrency());
  std::istringstream mem(value_after("/proc/meminfo", "MemTotal", ':'));
  double kib = 0;
  mem >> kib;
  m.memory_gib = kib / (1024.0 * 1024.0);
  m.os = value_after("/etc/os-release", "PRETTY_NAME", '=');
  utsname u{};
  m.kernel = uname(&u) == 0 ? u.release : "unknown";
  return m;
}

std::string machine_summary(const Machine& m) {
  std::ostringstream s;
  s.precision(3);
  s << m.cores << " x " << m.cpu << ", " << m.memory_gib << " GiB, " << m.os;
  return s.str();
}

}  // namespace tudp::eval
