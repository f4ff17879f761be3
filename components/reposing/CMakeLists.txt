# What every reposer and the executive share about re-posing, as a plain library.
add_library(exg_reposing_lib STATIC goal_flow.cpp reposer.cpp)
target_include_directories(exg_reposing_lib PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(exg_reposing_lib PUBLIC Eigen3::Eigen PRIVATE exg_warnings)

# The one lifecycle adapter every reposer component derives from (serving
# exg/reposer/propose): the runtime's side of the contract, kept out of the plain
# library above.
add_library(exg_reposer_component_lib STATIC reposer_component.cpp)
target_link_libraries(exg_reposer_component_lib PUBLIC exg_reposing_lib exg_component exg_types PRIVATE exg_warnings)
