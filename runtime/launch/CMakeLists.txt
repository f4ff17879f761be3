add_library(exg_launch SHARED check.cpp interfaces.cpp launch_file.cpp respawn_backoff.cpp supervisor.cpp)
target_link_libraries(exg_launch PUBLIC exg_container_lib yaml-cpp spdlog::spdlog PRIVATE exg_warnings)
