add_subdirectory(demo)
add_subdirectory(lifecycle_manager)
add_subdirectory(sim)
add_subdirectory(motion)
