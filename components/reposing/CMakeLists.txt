# What every reposer and the executive share about re-posing, as a plain library.
add_library(exg_reposing_lib STATIC goal_flow.cpp)
target_include_directories(exg_reposing_lib PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(exg_reposing_lib PUBLIC Eigen3::Eigen PRIVATE exg_warnings)
