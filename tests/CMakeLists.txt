add_subdirectory(sim)
add_subdirectory(tasks)
add_subdirectory(policy)
add_subdirectory(tools)
