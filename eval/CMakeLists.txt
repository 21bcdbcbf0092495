tudp_add_library(tudp_eval
  SOURCES machine.cpp observations.cpp policies.cpp rollout.cpp video.cpp charts.cpp
    records.cpp stats.cpp curves.cpp report.cpp report_write.cpp tables.cpp plots.cpp canvas.cpp field_plot.cpp dashboard.cpp html.cpp compare.cpp versus_expert.cpp grid_render.cpp sweep.cpp sweep_plan.cpp sweep_slurm.cpp
  DEPS tudp_tasks tudp_policy tudp_sim nlohmann_json::nlohmann_json yaml-cpp ${OpenCV_LIBS}
  SYSTEM_INCLUDES ${OpenCV_INCLUDE_DIRS})
