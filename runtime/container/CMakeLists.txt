add_library(exg_container_lib SHARED container.cpp plugin_loader.cpp)
target_link_libraries(exg_container_lib PUBLIC exg_component PRIVATE exg_warnings ${CMAKE_DL_LIBS})

add_executable(exg_container main.cpp)
target_link_libraries(exg_container PRIVATE exg_container_lib CLI11::CLI11 exg_warnings)
