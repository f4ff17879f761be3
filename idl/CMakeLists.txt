# Every message type: idlc makes the C structs and descriptors, gen_types.py the
# C++ value types, YAML conversions and the type registry. One library: exg_types.
set(EXG_IDL_FILES
  ${CMAKE_CURRENT_SOURCE_DIR}/std.idl
  ${CMAKE_CURRENT_SOURCE_DIR}/system.idl
  ${CMAKE_CURRENT_SOURCE_DIR}/demo.idl
  ${CMAKE_CURRENT_SOURCE_DIR}/bench.idl
  ${CMAKE_CURRENT_SOURCE_DIR}/sim.idl
  ${CMAKE_CURRENT_SOURCE_DIR}/motion.idl
  ${CMAKE_CURRENT_SOURCE_DIR}/perception.idl
  ${CMAKE_CURRENT_SOURCE_DIR}/grasping.idl
  ${CMAKE_CURRENT_SOURCE_DIR}/reposer.idl
  ${CMAKE_CURRENT_SOURCE_DIR}/executive.idl)
set(EXG_IDL_FILES ${EXG_IDL_FILES} PARENT_SCOPE)  # tests/interop generates Fast DDS types from them

idlc_generate(TARGET exg_idl_c FILES ${EXG_IDL_FILES}
  INCLUDES ${CMAKE_CURRENT_SOURCE_DIR} WARNINGS no-implicit-extensibility)

set(gen_dir ${CMAKE_CURRENT_BINARY_DIR}/gen)
set(gen_outputs ${gen_dir}/exg/msg/types.hpp ${gen_dir}/exg/msg/examples.hpp ${gen_dir}/types.cpp ${gen_dir}/exg/msg/yaml.hpp ${gen_dir}/yaml.cpp)
add_custom_command(
  OUTPUT ${gen_outputs}
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/gen_types.py ${gen_dir} ${EXG_IDL_FILES}
  DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/gen_types.py ${EXG_IDL_FILES}
  COMMENT "Generating C++ message types from idl/")

add_library(exg_types SHARED ${gen_dir}/types.cpp ${gen_dir}/yaml.cpp include/exg/msg/type_registry.cpp)
target_include_directories(exg_types PUBLIC ${gen_dir} ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_include_directories(exg_types PUBLIC ${CMAKE_CURRENT_BINARY_DIR})
# PRIVATE: the idlc sources are compiled into exg_types only, not into its users.
target_link_libraries(exg_types PRIVATE exg_idl_c)
target_link_libraries(exg_types PUBLIC CycloneDDS::ddsc yaml-cpp)
add_dependencies(exg_types exg_idl_c_generate)
target_link_libraries(exg_types PRIVATE exg_warnings)
