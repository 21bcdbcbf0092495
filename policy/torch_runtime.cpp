#include "policy/torch_runtime.h"

#include <ATen/Parallel.h>
#include <dlfcn.h>
#if defined(__GLIBC__)
#include <malloc.h>
#endif
#include <torch/cuda.h>
#include <torch/version.h>

#include <algorithm>
#include <thread>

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

void keep_freed_memory() {
#if defined(__GLIBC__)
  mallopt(M_MMAP_THRESHOLD, 32 << 20);  // glibc's largest
  mallopt(M_TRIM_THRESHOLD, 1 << 30);
#endif
}

void prepare_cpu_runtime(int threads) {
  limit_blas_threads();
  keep_freed_memory();
  set_torch_threads(threads > 0 ? threads
                                : std::max(1, static_cast<int>(std::thread::hardware_concurrency())));
}

}  // namespace tudp::policy
