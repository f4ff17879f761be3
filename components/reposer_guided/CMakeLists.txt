# The guided reposer: the learned critic proposes, reposer_mpc's model disposes. The
# library joins the two reposers' libraries; component.cpp is the thin adapter.
add_library(exg_reposer_guided_lib STATIC guided_reposer.cpp)
target_include_directories(exg_reposer_guided_lib PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(exg_reposer_guided_lib PUBLIC exg_reposer_mpc_lib exg_reposer_policy_lib PRIVATE exg_warnings)

exg_add_component(reposer_guided SOURCES component.cpp LIBS exg_reposer_guided_lib exg_reposer_component_lib)
