add_library(exg_component SHARED lifecycle.cpp parameters.cpp component.cpp registry.cpp log_sink.cpp)
target_link_libraries(exg_component PUBLIC exg_dds yaml-cpp PRIVATE exg_warnings)
