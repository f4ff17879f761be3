find_package(ompl REQUIRED)
find_package(fcl REQUIRED)
find_package(octomap REQUIRED)

# Motion planning as a plain library: robot model from the MJCF, FCL collision
# world, OMPL joint-space planning, push and grasp primitives. No DDS.
add_library(exg_planners STATIC robot_model.cpp scene_statics.cpp collision_world.cpp joint_planner.cpp primitives.cpp)
target_include_directories(exg_planners PUBLIC ${PROJECT_SOURCE_DIR})
target_include_directories(exg_planners SYSTEM PUBLIC ${OMPL_INCLUDE_DIRS})
target_link_libraries(exg_planners PUBLIC mujoco::mujoco Eigen3::Eigen PRIVATE ${OMPL_LIBRARIES} fcl ${OCTOMAP_LIBRARIES} exg_warnings)
