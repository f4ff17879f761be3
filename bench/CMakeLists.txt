add_executable(exg_bench_dds dds_roundtrip.cpp)
target_link_libraries(exg_bench_dds PRIVATE exg_dds CLI11::CLI11 exg_warnings)
