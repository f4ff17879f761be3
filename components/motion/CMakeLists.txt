exg_add_component(motion SOURCES component.cpp LIBS exg_planners)
