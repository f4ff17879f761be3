# The episode as a state machine over an interface to the system: no DDS, so its
# every path is unit-tested with a fake system.
add_library(exg_episode_machine_lib STATIC episode_machine.cpp)
target_include_directories(exg_episode_machine_lib PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(exg_episode_machine_lib PUBLIC exg_types exg_facts Eigen3::Eigen PRIVATE exg_reposing_lib exg_warnings)

# The machine over DDS, with the retry after a lost component.
add_library(exg_executive_lib STATIC episode.cpp)
target_link_libraries(exg_executive_lib PUBLIC exg_episode_machine_lib exg_dds exg_lifecycle_manager_lib PRIVATE exg_warnings)
exg_add_component(executive SOURCES component.cpp LIBS exg_executive_lib)
