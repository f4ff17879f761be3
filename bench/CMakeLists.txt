# Benchmarks: `make bench` runs them all (bench/run.sh) and prints one table.

# The table's logic (bench/table.hpp), also under test in tests/bench.
add_library(exg_bench_table_lib INTERFACE)
target_include_directories(exg_bench_table_lib INTERFACE ${PROJECT_SOURCE_DIR})
target_link_libraries(exg_bench_table_lib INTERFACE nlohmann_json::nlohmann_json)

# The programs; the sanitizer builds leave them out (EXG_BENCH=OFF).
if(NOT EXG_BENCH)
  return()
endif()

find_package(benchmark REQUIRED)

add_library(exg_bench_support INTERFACE)
target_link_libraries(exg_bench_support INTERFACE benchmark::benchmark nlohmann_json::nlohmann_json exg_warnings)

add_executable(exg_bench_dds dds_bench.cpp)
target_link_libraries(exg_bench_dds PRIVATE exg_dds CLI11::CLI11 exg_bench_support)

add_executable(exg_bench_sim sim_bench.cpp)
target_link_libraries(exg_bench_sim PRIVATE exg_sim_lib exg_container_lib exg_bench_support)
add_dependencies(exg_bench_sim exg_sim)

add_executable(exg_bench_planners planner_bench.cpp)
target_link_libraries(exg_bench_planners PRIVATE exg_planners exg_sim_lib exg_bench_support)

add_executable(exg_bench_perception perception_bench.cpp)
target_link_libraries(exg_bench_perception PRIVATE exg_pose_reasoner_lib exg_sim_lib exg_bench_support)

add_executable(exg_bench_box_fit box_fit_bench.cpp)
target_link_libraries(exg_bench_box_fit PRIVATE exg_perception_lib exg_sim_lib CLI11::CLI11 nlohmann_json::nlohmann_json exg_warnings)
target_include_directories(exg_bench_box_fit PRIVATE ${PROJECT_SOURCE_DIR})

add_executable(exg_bench_reposer reposer_bench.cpp)
target_link_libraries(exg_bench_reposer PRIVATE exg_reposer_mpc_lib exg_pose_reasoner_lib exg_sim_lib exg_perception_lib exg_warnings)

add_executable(exg_bench_rollout rollout_bench.cpp)
target_link_libraries(exg_bench_rollout PRIVATE exg_reposer_mpc_lib exg_grasping_lib exg_bench_support)
target_include_directories(exg_bench_rollout PRIVATE ${PROJECT_SOURCE_DIR})

add_executable(exg_bench_table table.cpp)
target_link_libraries(exg_bench_table PRIVATE exg_bench_table_lib CLI11::CLI11 exg_warnings)

add_executable(exg_bench_learned learned_bench.cpp)
target_link_libraries(exg_bench_learned PRIVATE exg_reposer_learned_lib exg_bench_support)
target_include_directories(exg_bench_learned PRIVATE ${PROJECT_SOURCE_DIR})

add_executable(exg_bench_decision decision_bench.cpp)
target_link_libraries(exg_bench_decision PRIVATE exg_reposer_guided_lib exg_component exg_pose_reasoner_lib exg_sim_lib exg_perception_lib
                      CLI11::CLI11 exg_bench_support)
target_include_directories(exg_bench_decision PRIVATE ${PROJECT_SOURCE_DIR})

# A diagnostic rather than a benchmark: one seed's pushes again, with contacts and torques.
add_executable(exg_push_replay push_replay.cpp)
target_link_libraries(exg_push_replay PRIVATE exg_sim_lib exg_planners CLI11::CLI11 nlohmann_json::nlohmann_json exg_warnings)
target_include_directories(exg_push_replay PRIVATE ${PROJECT_SOURCE_DIR})
