tudp_add_library(tudp_policy
  SOURCES torch_runtime.cpp
  DEPS tudp_sim ${TORCH_LIBRARIES})
