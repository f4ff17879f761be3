# The Foxglove WebSocket protocol's server side, on websocketpp and standalone asio
# (Debian's libwebsocketpp-dev, libasio-dev). C++17: websocketpp 0.8.2 does not build
# as C++20; its header keeps websocketpp out of everything that includes it.
find_package(Threads REQUIRED)
add_library(exg_foxglove_ws STATIC ws_server.cpp)
set_target_properties(exg_foxglove_ws PROPERTIES CXX_STANDARD 17 POSITION_INDEPENDENT_CODE ON)
target_include_directories(exg_foxglove_ws PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(exg_foxglove_ws PRIVATE nlohmann_json::nlohmann_json Threads::Threads exg_warnings)
