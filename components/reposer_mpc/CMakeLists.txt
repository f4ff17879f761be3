# The model-predictive reposer: internal MuJoCo model and CEM as a plain library,
# component.cpp the thin adapter serving exg/reposer/propose.
add_library(exg_reposer_mpc_lib STATIC internal_model.cpp mpc.cpp mpc_reposer.cpp physics_belief.cpp reachability.cpp)
target_include_directories(exg_reposer_mpc_lib PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(exg_reposer_mpc_lib PUBLIC exg_reposing_lib exg_planners exg_grasping_lib exg_pose_reasoner_lib mujoco::mujoco Threads::Threads
  PRIVATE spdlog::spdlog exg_warnings)

exg_add_component(reposer_mpc SOURCES component.cpp LIBS exg_reposer_mpc_lib exg_reposer_component_lib)
