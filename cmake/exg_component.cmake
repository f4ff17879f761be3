# exg_add_component(NAME SOURCES ... [LIBS ...])
# Builds components/<NAME> as the plugin lib/exg_plugins/libexg_<NAME>.so, loadable
# by exg_container; its types are registered with EXG_REGISTER_COMPONENT.
function(exg_add_component name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_library(exg_${name} MODULE ${ARG_SOURCES})
  target_link_libraries(exg_${name} PRIVATE exg_component exg_warnings ${ARG_LIBS})
  set_target_properties(exg_${name} PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${EXG_PLUGIN_DIR})
endfunction()
