find_package(PCL 1.13 REQUIRED COMPONENTS common search features filters segmentation sample_consensus)

# Perception as a plain library; the component adapts it.
add_library(exg_perception_lib STATIC perception.cpp)
target_include_directories(exg_perception_lib PUBLIC ${PROJECT_SOURCE_DIR})
target_include_directories(exg_perception_lib SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
target_link_libraries(exg_perception_lib PUBLIC Eigen3::Eigen exg_facts PRIVATE ${PCL_LIBRARIES} exg_warnings)

exg_add_component(perception SOURCES component.cpp LIBS exg_perception_lib exg_depth_sensor_lib)
