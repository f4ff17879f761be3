# The algorithm (liveliness tracking) is a plain library; the plugin adapts it.
add_library(exg_lifecycle_manager_lib STATIC heartbeat_watch.cpp liveliness.cpp loss_watch.cpp)
target_link_libraries(exg_lifecycle_manager_lib PUBLIC exg_component PRIVATE exg_warnings)
exg_add_component(lifecycle_manager SOURCES component.cpp LIBS exg_lifecycle_manager_lib)
