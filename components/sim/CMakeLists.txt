find_package(mujoco REQUIRED)
find_package(PCL 1.13 REQUIRED COMPONENTS common filters io search kdtree registration)
find_package(Eigen3 REQUIRED)
find_library(OSMESA_LIBRARY OSMesa REQUIRED)

# The depth sensor's facts and their file, shared by the sim and perception.
add_library(exg_depth_sensor_lib STATIC depth_sensor.cpp)
target_include_directories(exg_depth_sensor_lib PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(exg_depth_sensor_lib PRIVATE yaml-cpp exg_warnings)

# The simulated world as a plain library: episodes, physics and control, cameras,
# clouds, the depth sensor model. No DDS; components/sim/component.cpp adapts it.
add_library(exg_sim_lib STATIC episode.cpp world.cpp commands.cpp cameras.cpp depth_noise.cpp cloud.cpp)
target_include_directories(exg_sim_lib PUBLIC ${PROJECT_SOURCE_DIR})
target_include_directories(exg_sim_lib SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
target_link_libraries(exg_sim_lib PUBLIC mujoco::mujoco exg_depth_sensor_lib exg_facts PRIVATE ${PCL_LIBRARIES} Eigen3::Eigen ${OSMESA_LIBRARY} yaml-cpp exg_warnings)

exg_add_component(sim SOURCES component.cpp LIBS exg_sim_lib)
