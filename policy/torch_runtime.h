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
// glibc hands freed blocks of more than 128 KiB back to the kernel, so every training step
// page-faults its activations in again (a third of a step's time was the kernel's): keep blocks up
// to 32 MiB in the heap and do not trim it (measured, batch 32, 4 cameras: the baseline's step
// 133 -> 67 ms, TUDP's 153 -> 113 ms). A no-op outside glibc.
void keep_freed_memory();
// What every torch entry point (training, loading a policy, the benchmark) runs first:
// limit_blas_threads, keep_freed_memory, and `threads` intra-op threads (<= 0: the core count).
void prepare_cpu_runtime(int threads);

}  // namespace tudp::policy
