add_executable(exg_bench_dds dds_roundtrip.cpp)
target_link_libraries(exg_bench_dds PRIVATE exg_dds CLI11::CLI11 exg_warnings)

add_executable(exg_bench_sim sim_bench.cpp)
target_link_libraries(exg_bench_sim PRIVATE exg_sim_lib exg_container_lib exg_warnings)
add_dependencies(exg_bench_sim exg_sim)
