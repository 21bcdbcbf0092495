tudp_add_library(tudp_eval
  SOURCES machine.cpp
  DEPS tudp_sim nlohmann_json::nlohmann_json)
