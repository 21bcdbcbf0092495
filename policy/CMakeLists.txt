tudp_add_library(tudp_policy
  SOURCES torch_runtime.cpp config.cpp vocabulary.cpp nn.cpp data.cpp algorithms.cpp trainer.cpp train.cpp
          inference.cpp predict.cpp probe.cpp field.cpp bench.cpp
  DEPS tudp_sim ${TORCH_LIBRARIES} nlohmann_json::nlohmann_json yaml-cpp)
