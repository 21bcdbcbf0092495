// What the policy layer's LibTorch is and can do, without including torch (tools and eval use this).
#pragma once

#include <string>

namespace tudp::policy {

std::string torch_version();
bool cuda_available();
int cuda_device_count();
// torch's intra-op threads (Debian's libtorch starts with 1; tudp-bench sets it to the core count).
int torch_threads();
void set_torch_threads(int n);
// OpenBLAS's own threads fight torch's for the cores (ENVIRONMENT.md): one thread, when the loaded
// BLAS is OpenBLAS (a no-op otherwise; OPENBLAS_NUM_THREADS=1 in the environment does the same)
void limit_blas_threads();

}  // namespace tudp::policy
