tudp_add_library(tudp_tasks
  SOURCES
    task.cpp colors.cpp spawn.cpp env.cpp keyframes.cpp demo.cpp registry.cpp
    open_drawer.cpp turn_tap.cpp push_buttons.cpp slide_block_to_color_target.cpp
  DEPS tudp_sim)
