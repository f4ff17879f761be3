# Pose reasoning as a plain library.
add_library(exg_pose_reasoner_lib STATIC pose_reasoner.cpp)
target_include_directories(exg_pose_reasoner_lib PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(exg_pose_reasoner_lib PUBLIC exg_grasping_lib exg_perception_lib exg_planners PRIVATE exg_warnings)

exg_add_component(pose_reasoner SOURCES component.cpp LIBS exg_pose_reasoner_lib)
