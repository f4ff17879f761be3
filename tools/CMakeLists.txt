add_executable(exg exg/main.cpp exg/cli_common.cpp exg/topic_commands.cpp exg/system_commands.cpp exg/sim_commands.cpp exg/eval_commands.cpp exg/process_memory.cpp exg/report_commands.cpp)
target_link_libraries(exg PRIVATE exg_launch exg_graph exg_container_lib exg_sim_lib exg_lifecycle_manager_lib CLI11::CLI11 nlohmann_json::nlohmann_json exg_warnings)
