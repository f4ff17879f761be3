add_library(exg_graph SHARED graph.cpp topic_tap.cpp)
target_link_libraries(exg_graph PUBLIC exg_dds exg_types PRIVATE exg_warnings)
