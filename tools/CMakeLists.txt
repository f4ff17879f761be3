# The evaluator's rules and results files, a plain library (tested without DDS).
add_library(exg_results_lib STATIC exg/results.cpp)
target_include_directories(exg_results_lib PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(exg_results_lib PUBLIC exg_types nlohmann_json::nlohmann_json Eigen3::Eigen PRIVATE exg_warnings)
add_executable(exg exg/main.cpp exg/cli_common.cpp exg/topic_commands.cpp exg/system_commands.cpp exg/sim_commands.cpp exg/eval_commands.cpp exg/process_memory.cpp exg/report_commands.cpp exg/doctor_command.cpp exg/service_commands.cpp exg/bag_commands.cpp exg/view_command.cpp exg/security_commands.cpp)
add_dependencies(exg exg_train exg_container exg_foxglove_bridge)
target_compile_definitions(exg PRIVATE EXG_VERSION="${PROJECT_VERSION}")
target_link_libraries(exg PRIVATE exg_security exg_launch exg_graph exg_bag exg_container_lib exg_sim_lib exg_lifecycle_manager_lib exg_results_lib CLI11::CLI11 nlohmann_json::nlohmann_json exg_warnings)
# `exg train` runs this (libtorch stays out of the exg command line itself).
add_executable(exg_train train/main.cpp)
target_link_libraries(exg_train PRIVATE exg_reposer_learned_lib CLI11::CLI11 exg_warnings)
target_include_directories(exg_train PRIVATE ${PROJECT_SOURCE_DIR})
