# The learned reposer, as plain libraries: what the runtime needs (HACMan's observation,
# the TD3 actor-critic in libtorch, kept inside td3.cpp, and the policy's settings and
# actions) apart from training (the headless environment, replay and trainer, which
# bring the simulator in). The plugin links the runtime part only.
find_package(Torch REQUIRED)
add_library(exg_reposer_policy_lib STATIC observation.cpp td3.cpp policy.cpp learned_reposer.cpp)
target_include_directories(exg_reposer_policy_lib PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(exg_reposer_policy_lib PUBLIC exg_reposing_lib exg_planners exg_reposer_mpc_lib Eigen3::Eigen
  PRIVATE ${TORCH_LIBRARIES} nlohmann_json::nlohmann_json mujoco::mujoco spdlog::spdlog exg_warnings)

add_library(exg_reposer_learned_lib STATIC replay.cpp train_env.cpp trainer.cpp)
target_link_libraries(exg_reposer_learned_lib PUBLIC exg_reposer_policy_lib exg_pose_reasoner_lib exg_sim_lib
  PRIVATE ${TORCH_LIBRARIES} nlohmann_json::nlohmann_json mujoco::mujoco exg_warnings)

exg_add_component(reposer_learned SOURCES component.cpp LIBS exg_reposer_policy_lib exg_reposer_component_lib)
