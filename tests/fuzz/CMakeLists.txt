# libFuzzer targets; the whole build is instrumented for coverage and ASan/UBSan by
# scripts/fuzz.sh (CMAKE_CXX_FLAGS), these link libFuzzer's main.
foreach(target launch_fuzz perception_fuzz cdr_fuzz)
  add_executable(${target} ${target}.cpp)
  target_include_directories(${target} PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_options(${target} PRIVATE -fsanitize=fuzzer)
endforeach()
target_link_libraries(launch_fuzz PRIVATE exg_launch)
target_link_libraries(perception_fuzz PRIVATE exg_perception_lib)
target_link_libraries(cdr_fuzz PRIVATE exg_types)
