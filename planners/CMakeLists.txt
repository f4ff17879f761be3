find_package(ompl REQUIRED)
find_package(fcl REQUIRED)
find_package(octomap REQUIRED)

# Motion planning as a plain library: robot model from the MJCF, FCL collision
# world, OMPL joint-space planning, push and grasp primitives. No DDS.
# The facts of the scene (models/scene.xml) and the gripper (bringup/params/gripper.yaml,
# models/panda.xml), for every library that needs one; small, so the sim, perception
# and the executive link it without the planners.
add_library(exg_facts STATIC scene_statics.cpp scene_facts.cpp gripper_facts.cpp)
target_include_directories(exg_facts PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(exg_facts PUBLIC mujoco::mujoco Eigen3::Eigen PRIVATE yaml-cpp exg_warnings)

add_library(exg_planners STATIC robot_model.cpp collision_world.cpp joint_planner.cpp primitives.cpp)
target_include_directories(exg_planners PUBLIC ${PROJECT_SOURCE_DIR})
target_include_directories(exg_planners SYSTEM PUBLIC ${OMPL_INCLUDE_DIRS})
target_link_libraries(exg_planners PUBLIC exg_facts mujoco::mujoco Eigen3::Eigen PRIVATE ${OMPL_LIBRARIES} fcl ${OCTOMAP_LIBRARIES} exg_warnings)
