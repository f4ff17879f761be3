add_library(exg_executive_lib STATIC episode.cpp)
target_link_libraries(exg_executive_lib PUBLIC exg_dds PRIVATE exg_reposing_lib exg_warnings)
exg_add_component(executive SOURCES component.cpp LIBS exg_executive_lib)
