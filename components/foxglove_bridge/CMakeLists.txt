# The Foxglove bridge: exgrasp's messages in Foxglove's schemas as a plain library,
# the component that serves them and every DDS topic over the Foxglove WebSocket protocol.
add_library(exg_foxglove_scene STATIC scene_messages.cpp)
set_target_properties(exg_foxglove_scene PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_include_directories(exg_foxglove_scene PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(exg_foxglove_scene PUBLIC exg_types Eigen3::Eigen nlohmann_json::nlohmann_json PRIVATE exg_warnings)

exg_add_component(foxglove_bridge SOURCES component.cpp LIBS exg_foxglove_scene exg_foxglove_ws exg_graph exg_planners)
