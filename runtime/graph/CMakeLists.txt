add_library(exg_graph SHARED graph.cpp)
target_link_libraries(exg_graph PUBLIC exg_dds PRIVATE exg_warnings)
