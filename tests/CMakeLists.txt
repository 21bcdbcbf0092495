add_subdirectory(sim)
add_subdirectory(tasks)
add_subdirectory(tools)
