tudp_add_library(tudp_policy
  SOURCES torch_runtime.cpp config.cpp vocabulary.cpp nn.cpp data.cpp algorithms.cpp trainer.cpp train.cpp
          inference.cpp ensemble.cpp predict.cpp probe.cpp field.cpp bench.cpp
  DEPS tudp_sim ${TORCH_LIBRARIES} nlohmann_json::nlohmann_json yaml-cpp)
# tudp_torch_standard(target): clang 14 cannot compile Debian's LibTorch headers as C++20 (libstdc++ 12's
# constexpr std::vector of the then incomplete c10::IValue), so under clang (tools/sanitize.sh's tree)
# the targets that include them build as C++17; config.cpp includes no LibTorch and keeps C++20
function(tudp_torch_standard target)
  if(CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    set_target_properties(${target} PROPERTIES CXX_STANDARD 17)
  endif()
endfunction()
tudp_torch_standard(tudp_policy)
if(CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  set_source_files_properties(config.cpp PROPERTIES COMPILE_OPTIONS -std=c++20)
endif()
