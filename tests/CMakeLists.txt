# One ctest test per executable, each on its own DDS domain so tests running in
# parallel never see each other's participants.
set(EXG_NEXT_TEST_DOMAIN 100 CACHE INTERNAL "")
function(exg_add_test name)
  cmake_parse_arguments(ARG "" "TIMEOUT" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE GTest::gtest GTest::gtest_main exg_warnings ${ARG_LIBS})
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})
  add_test(NAME ${name} COMMAND ${name})
  if(NOT ARG_TIMEOUT)
    set(ARG_TIMEOUT 120)
  endif()
  set_tests_properties(${name} PROPERTIES TIMEOUT ${ARG_TIMEOUT}
    ENVIRONMENT "EXG_DOMAIN=${EXG_NEXT_TEST_DOMAIN};CYCLONEDDS_URI=file://${PROJECT_SOURCE_DIR}/bringup/cyclonedds.xml")
  math(EXPR next "${EXG_NEXT_TEST_DOMAIN} + 1")
  set(EXG_NEXT_TEST_DOMAIN ${next} CACHE INTERNAL "")
endfunction()

exg_add_test(lifecycle_test SOURCES runtime/lifecycle_test.cpp LIBS exg_component)
exg_add_test(parameters_test SOURCES runtime/parameters_test.cpp LIBS exg_component)
exg_add_test(types_test SOURCES idl/types_test.cpp LIBS exg_dds)
exg_add_test(no_oracle_test SOURCES idl/no_oracle_test.cpp)
exg_add_test(results_test SOURCES tools/results_test.cpp LIBS exg_results_lib)
exg_add_test(grasp_judgement_test SOURCES components/executive/grasp_judgement_test.cpp)
exg_add_test(dds_test SOURCES runtime/dds_test.cpp LIBS exg_dds)
# Shared memory between two processes and a real iox-roudi (Debian's iceoryx package,
# which scripts/install-deps.sh installs).
find_program(EXG_IOX_ROUDI iox-roudi)
add_executable(shm_peer runtime/shm_peer.cpp)
target_link_libraries(shm_peer PRIVATE exg_dds exg_warnings)
target_include_directories(shm_peer PRIVATE ${PROJECT_SOURCE_DIR})
exg_add_test(shared_memory_test SOURCES runtime/shared_memory_test.cpp LIBS exg_dds)
target_compile_definitions(shared_memory_test PRIVATE SHM_PEER="$<TARGET_FILE:shm_peer>")
add_dependencies(shared_memory_test shm_peer exg)
add_test(NAME shared_memory_roudi_start COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/runtime/roudi_fixture.sh start ${EXG_IOX_ROUDI} ${PROJECT_SOURCE_DIR})
add_test(NAME shared_memory_roudi_stop COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/runtime/roudi_fixture.sh stop ${EXG_IOX_ROUDI} ${PROJECT_SOURCE_DIR})
set_tests_properties(shared_memory_roudi_start PROPERTIES FIXTURES_SETUP roudi TIMEOUT 30)
set_tests_properties(shared_memory_roudi_stop PROPERTIES FIXTURES_CLEANUP roudi TIMEOUT 30)
set_tests_properties(shared_memory_test PROPERTIES FIXTURES_REQUIRED roudi)
exg_add_test(component_test SOURCES runtime/component_test.cpp LIBS exg_component)
exg_add_test(container_test SOURCES runtime/container_test.cpp LIBS exg_container_lib)
exg_add_test(launch_test SOURCES runtime/launch_test.cpp LIBS exg_launch)
exg_add_test(graph_test SOURCES runtime/graph_test.cpp LIBS exg_graph)
exg_add_test(liveliness_test SOURCES components/lifecycle_manager/liveliness_test.cpp LIBS exg_lifecycle_manager_lib)
exg_add_test(demo_integration_test SOURCES integration/demo_test.cpp LIBS exg_dds TIMEOUT 300)
# The integration test drives the real binaries.
add_dependencies(demo_integration_test exg exg_container exg_demo exg_lifecycle_manager)
add_dependencies(container_test exg_demo exg_container)
add_dependencies(launch_test exg_demo)
# --check constructs every component of the shipped launch files.
exg_add_test(launch_check_test SOURCES integration/launch_check_test.cpp LIBS exg_launch TIMEOUT 120)
add_dependencies(launch_check_test exg_demo exg_lifecycle_manager exg_sim exg_perception exg_grasping exg_pose_reasoner
                 exg_motion exg_executive exg_reposer_mpc exg_reposer_learned exg_reposer_guided)
exg_add_test(sim_world_test SOURCES components/sim/world_test.cpp LIBS exg_sim_lib exg_perception_lib TIMEOUT 300)
exg_add_test(depth_noise_test SOURCES components/sim/depth_noise_test.cpp LIBS exg_sim_lib Eigen3::Eigen TIMEOUT 300)
exg_add_test(sim_component_test SOURCES components/sim/sim_component_test.cpp LIBS exg_container_lib TIMEOUT 300)
add_dependencies(sim_component_test exg_sim)
exg_add_test(sim_launch_test SOURCES integration/sim_launch_test.cpp TIMEOUT 120)
add_dependencies(sim_launch_test exg exg_container exg_sim exg_perception exg_grasping exg_pose_reasoner exg_motion)
exg_add_test(planners_test SOURCES planners/planners_test.cpp LIBS exg_planners exg_sim_lib TIMEOUT 300)
exg_add_test(motion_component_test SOURCES components/motion/motion_component_test.cpp LIBS exg_container_lib TIMEOUT 300)
add_dependencies(motion_component_test exg_motion exg_sim)
exg_add_test(perception_test SOURCES components/perception/perception_test.cpp LIBS exg_perception_lib exg_sim_lib TIMEOUT 300)
exg_add_test(perception_component_test SOURCES components/perception/perception_component_test.cpp LIBS exg_container_lib TIMEOUT 300)
add_dependencies(perception_component_test exg_perception exg_sim exg_grasping exg_pose_reasoner)
exg_add_test(planar_test SOURCES components/grasping/planar_test.cpp LIBS exg_grasping_lib exg_perception_lib exg_sim_lib TIMEOUT 300)
exg_add_test(antipodal_test SOURCES components/grasping/antipodal_test.cpp LIBS exg_grasping_lib exg_perception_lib TIMEOUT 300)
exg_add_test(bench_table_test SOURCES bench/table_test.cpp LIBS exg_bench_table_lib)
exg_add_test(pose_reasoner_test SOURCES components/pose_reasoner/pose_reasoner_test.cpp LIBS exg_pose_reasoner_lib TIMEOUT 300)
exg_add_test(episode_test SOURCES components/executive/episode_test.cpp LIBS exg_container_lib TIMEOUT 300)
add_dependencies(episode_test exg_sim exg_perception exg_grasping exg_pose_reasoner exg_motion exg_executive)
exg_add_test(eval_test SOURCES integration/eval_test.cpp LIBS nlohmann_json::nlohmann_json exg_dds TIMEOUT 600)
add_dependencies(eval_test exg exg_container exg_sim exg_perception exg_grasping exg_pose_reasoner exg_motion exg_executive
  exg_reposer_mpc exg_lifecycle_manager)
exg_add_test(reposer_mpc_test SOURCES components/reposer_mpc/mpc_test.cpp
  LIBS exg_reposer_mpc_lib exg_pose_reasoner_lib exg_sim_lib exg_perception_lib TIMEOUT 300)
exg_add_test(reposer_swap_test SOURCES integration/reposer_swap_test.cpp LIBS exg_dds TIMEOUT 300)
add_dependencies(reposer_swap_test exg exg_container exg_sim exg_perception exg_grasping exg_pose_reasoner exg_motion
  exg_reposer_mpc exg_executive exg_lifecycle_manager)
exg_add_test(goal_flow_test SOURCES components/reposing/goal_flow_test.cpp LIBS exg_reposing_lib)
exg_add_test(faults_test SOURCES integration/faults_test.cpp LIBS exg_dds exg_results_lib nlohmann_json::nlohmann_json TIMEOUT 1500)
add_dependencies(faults_test exg exg_container exg_sim exg_perception exg_grasping exg_pose_reasoner exg_motion
  exg_reposer_mpc exg_executive exg_lifecycle_manager)
exg_add_test(bad_input_test SOURCES integration/bad_input_test.cpp LIBS exg_dds TIMEOUT 300)
add_dependencies(bad_input_test exg exg_container exg_sim exg_perception exg_grasping exg_pose_reasoner exg_motion
  exg_reposer_mpc exg_reposer_learned exg_executive)
# Under ASan it takes about 170 s on two quiet cores.
exg_add_test(td3_test SOURCES components/reposer_learned/td3_test.cpp LIBS exg_reposer_learned_lib TIMEOUT 600)
exg_add_test(replay_test SOURCES components/reposer_learned/replay_test.cpp LIBS exg_reposer_learned_lib TIMEOUT 60)
exg_add_test(observation_test SOURCES components/reposer_learned/observation_test.cpp LIBS exg_reposer_learned_lib
  TIMEOUT 120)
exg_add_test(train_env_test SOURCES components/reposer_learned/train_env_test.cpp LIBS exg_reposer_learned_lib
  TIMEOUT 300)
exg_add_test(trainer_test SOURCES components/reposer_learned/trainer_test.cpp LIBS exg_reposer_learned_lib
  TIMEOUT 300)
exg_add_test(learned_swap_test SOURCES integration/learned_swap_test.cpp LIBS exg_dds TIMEOUT 420)
add_dependencies(learned_swap_test exg exg_train exg_container exg_sim exg_perception exg_grasping exg_pose_reasoner
  exg_motion exg_reposer_mpc exg_reposer_learned exg_reposer_guided exg_executive exg_lifecycle_manager)
# reposer_learned's plugin is the runtime alone: no training environment, no simulator.
add_test(NAME reposer_learned_plugin_is_runtime_only
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tools/symbols.sh $<TARGET_FILE:exg_reposer_learned>
    "ReposerLearned" "TrainEnv|Trainer|exg::sim::")

# Every reposer against one contract (last, so that adding it moved no other test's domain).
exg_add_test(reposer_contract_test SOURCES components/reposing/reposer_contract_test.cpp
  LIBS exg_reposer_mpc_lib exg_reposer_policy_lib exg_reposer_guided_lib exg_pose_reasoner_lib exg_sim_lib exg_perception_lib TIMEOUT 300)
exg_add_test(facts_test SOURCES facts/facts_test.cpp LIBS exg_reposer_learned_lib exg_sim_lib exg_episode_machine_lib)
exg_add_test(episode_machine_test SOURCES components/executive/episode_machine_test.cpp LIBS exg_episode_machine_lib)
exg_add_test(mcap_test SOURCES runtime/mcap_test.cpp LIBS exg_mcap)
exg_add_test(bag_test SOURCES integration/bag_test.cpp LIBS exg_mcap exg_dds nlohmann_json::nlohmann_json TIMEOUT 300)
exg_add_test(bag_replay_test SOURCES integration/bag_replay_test.cpp LIBS exg_mcap exg_dds nlohmann_json::nlohmann_json TIMEOUT 300)
exg_add_test(bridge_test SOURCES integration/bridge_test.cpp LIBS exg_dds nlohmann_json::nlohmann_json TIMEOUT 300)
add_dependencies(bridge_test exg exg_container exg_demo exg_foxglove_bridge)
# Two hosts as network namespaces (root; skipped otherwise), faults on their link.
exg_add_test(two_hosts_test SOURCES integration/two_hosts_test.cpp LIBS exg_dds exg_results_lib nlohmann_json::nlohmann_json TIMEOUT 1500)
set_tests_properties(two_hosts_test PROPERTIES SKIP_REGULAR_EXPRESSION "\\[  SKIPPED \\]")  # shown as skipped, not passed
add_dependencies(two_hosts_test exg exg_container exg_sim exg_perception exg_grasping exg_pose_reasoner exg_motion
  exg_reposer_mpc exg_executive exg_lifecycle_manager)
# DDS Security: keystores, outsiders kept out, per-component permissions, bad credentials, a secured episode.
exg_add_test(security_test SOURCES integration/security_test.cpp LIBS exg_dds exg_security nlohmann_json::nlohmann_json
  TIMEOUT 600)
add_dependencies(security_test exg exg_container exg_demo exg_sim exg_perception exg_grasping exg_pose_reasoner
  exg_motion exg_reposer_mpc exg_executive exg_lifecycle_manager)
# Another DDS: Fast DDS 2.9 reads and writes exgrasp's topics, components included.
add_subdirectory(interop)
# CDR straight to and from the C++ types, byte for byte against idlc's.
exg_add_test(cdr_test SOURCES idl/cdr_test.cpp LIBS exg_dds)
