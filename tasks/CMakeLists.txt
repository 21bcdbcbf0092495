tudp_add_library(tudp_tasks
  SOURCES
    task.cpp colors.cpp spawn.cpp env.cpp keyframes.cpp demo.cpp registry.cpp image_io.cpp dataset.cpp robomimic.cpp
    generate.cpp polygon.cpp
    open_drawer.cpp turn_tap.cpp push_buttons.cpp slide_block_to_color_target.cpp
    stack_blocks.cpp close_jar.cpp
    reach_and_drag.cpp sweep_to_dustpan_of_size.cpp
    meat_off_grill.cpp place_wine_at_rack_location.cpp
    put_item_in_drawer.cpp put_money_in_safe.cpp
    put_groceries_in_cupboard.cpp
    insert_onto_square_peg.cpp light_bulb_in.cpp
    stack_cups.cpp place_shape_in_shape_sorter.cpp
    place_cups.cpp
  DEPS tudp_sim nlohmann_json::nlohmann_json ${OpenCV_LIBS}
  SYSTEM_INCLUDES ${OpenCV_INCLUDE_DIRS})
# the robomimic export: libhdf5 by its file paths (FindHDF5 needs C enabled, which a consumer of the
# installed package may not have), its headers private: no header of the layer includes hdf5.h
target_link_libraries(tudp_tasks PRIVATE ${HDF5_C_LIBRARIES})
target_include_directories(tudp_tasks SYSTEM PRIVATE ${HDF5_C_INCLUDE_DIRS})
