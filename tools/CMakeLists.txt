add_executable(tudp-bench main.cpp assets.cpp cmd_info.cpp cmd_bench.cpp cmd_run.cpp
               cmd_render.cpp cmd_video.cpp cmd_bench_render.cpp render_files.cpp egl_env.cpp cmd_demos.cpp cmd_train.cpp cmd_eval.cpp cmd_probe.cpp cmd_field.cpp cmd_export.cpp checkpoint_samples.cpp
               cmd_report.cpp)
target_link_libraries(tudp-bench PRIVATE tudp_eval tudp_tasks tudp_policy tudp_sim CLI11::CLI11 nlohmann_json::nlohmann_json
                      yaml-cpp fcl ${OMPL_LIBRARIES} ${OpenCV_LIBS})
target_include_directories(tudp-bench PRIVATE ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR}/generated)
target_include_directories(tudp-bench SYSTEM PRIVATE ${OMPL_INCLUDE_DIRS} ${OpenCV_INCLUDE_DIRS})
target_compile_options(tudp-bench PRIVATE ${TUDP_WARNINGS})
target_compile_definitions(tudp-bench PRIVATE TUDP_ASSETS_DIR="${PROJECT_SOURCE_DIR}/assets"
                           TUDP_INSTALL_ASSETS_DIR="${TUDP_INSTALL_ASSETS_DIR}")
# the binary sits at build/tudp-bench, where the README's commands expect it
set_target_properties(tudp-bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
# the presets, embedded so that `run` needs no file beside the binary
file(READ ${PROJECT_SOURCE_DIR}/eval/presets/quick.yaml TUDP_PRESET_QUICK)
file(READ ${PROJECT_SOURCE_DIR}/eval/presets/standard.yaml TUDP_PRESET_STANDARD)
file(READ ${PROJECT_SOURCE_DIR}/eval/presets/paper.yaml TUDP_PRESET_PAPER)
configure_file(${PROJECT_SOURCE_DIR}/tools/presets.h.in ${PROJECT_BINARY_DIR}/generated/presets.h @ONLY)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS
             ${PROJECT_SOURCE_DIR}/eval/presets/quick.yaml ${PROJECT_SOURCE_DIR}/eval/presets/standard.yaml
             ${PROJECT_SOURCE_DIR}/eval/presets/paper.yaml)
