// A description of the machine a run or benchmark happened on, recorded beside every figure.
#pragma once

#include <string>

namespace tudp::eval {

struct Machine {
  std::string cpu;        // /proc/cpuinfo "model name"
  int cores = 0;          // hardware threads
  double memory_gib = 0;  // /proc/meminfo MemTotal
  std::string os;         // /etc/os-release PRETTY_NAME
  std::string kernel;     // uname -r
};

Machine describe_machine();
// "2 x Intel(R) Xeon(R) ..., 23.4 GiB, Debian GNU/Linux 12 (bookworm)"
std::string machine_summary(const Machine& m);

}  // namespace tudp::eval
