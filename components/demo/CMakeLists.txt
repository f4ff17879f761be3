exg_add_component(demo SOURCES talker.cpp listener.cpp)
