# The learned reposer: HACMan's observation and the training environment (plain), the
# TD3 actor-critic (libtorch, kept inside td3.cpp), as plain libraries.
find_package(Torch REQUIRED)
add_library(exg_reposer_learned_lib STATIC observation.cpp replay.cpp td3.cpp train_env.cpp trainer.cpp)
target_include_directories(exg_reposer_learned_lib PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(exg_reposer_learned_lib PUBLIC exg_reposing_lib exg_planners exg_reposer_mpc_lib
  exg_pose_reasoner_lib exg_sim_lib Eigen3::Eigen
  PRIVATE ${TORCH_LIBRARIES} nlohmann_json::nlohmann_json mujoco::mujoco exg_warnings)

exg_add_component(reposer_learned SOURCES component.cpp LIBS exg_reposer_learned_lib)
