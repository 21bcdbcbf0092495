#include "policy/torch_runtime.h"

#include <ATen/Parallel.h>
#include <dlfcn.h>
#include <torch/cuda.h>
#include <torch/version.h>

namespace tudp::policy {

std::string torch_version() {
  return TORCH_VERSION;
}
bool cuda_available() {
  return torch::cuda::is_available();
}
int cuda_device_count() {
  return static_cast<int>(torch::cuda::device_count());
}
int torch_threads() {
  return at::get_num_threads();
}
void set_torch_threads(int n) {
  at::set_num_threads(n);
}

void limit_blas_threads() {
  using SetThreads = void (*)(int);
  if (auto* f = reinterpret_cast<SetThreads>(dlsym(RTLD_DEFAULT, "openblas_set_num_threads"))) f(1);
}

}  // namespace tudp::policy
