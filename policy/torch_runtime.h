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

}  // namespace tudp::policy
