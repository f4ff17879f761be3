# Grasp detection as a plain library: the planar baseline and the 6-DoF sampler.
add_library(exg_grasping_lib STATIC planar.cpp antipodal.cpp)
target_include_directories(exg_grasping_lib PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(exg_grasping_lib PUBLIC Eigen3::Eigen exg_planners PRIVATE exg_warnings)

exg_add_component(grasping SOURCES component.cpp LIBS exg_grasping_lib)
