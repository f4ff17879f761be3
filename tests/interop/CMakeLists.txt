# Another DDS: a Fast DDS 2.9 relay built from idl/ with fastddsgen (as a ROS 2 Humble
# user's own program would be), and the test that exchanges exgrasp's messages with it.
find_program(FASTDDSGEN fastddsgen REQUIRED)
find_package(fastrtps REQUIRED)

set(fastdds_dir ${CMAKE_CURRENT_BINARY_DIR}/fastdds)
set(fastdds_sources)
foreach(idl ${EXG_IDL_FILES})
  get_filename_component(stem ${idl} NAME_WE)
  list(APPEND fastdds_sources ${fastdds_dir}/${stem}.cxx ${fastdds_dir}/${stem}PubSubTypes.cxx)
endforeach()
add_custom_command(
  OUTPUT ${fastdds_sources}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${fastdds_dir}
  COMMAND ${FASTDDSGEN} -replace -d ${fastdds_dir} -I ${PROJECT_SOURCE_DIR}/idl ${EXG_IDL_FILES}
  DEPENDS ${EXG_IDL_FILES}
  COMMENT "Generating Fast DDS types from idl/ with fastddsgen")
# Every file of idl/ compiles for Fast DDS, not only the two types the relay carries.
add_library(exg_fastdds_types STATIC ${fastdds_sources})
target_include_directories(exg_fastdds_types PUBLIC ${fastdds_dir})
target_link_libraries(exg_fastdds_types PUBLIC fastrtps fastcdr)

add_executable(fastdds_relay fastdds_relay.cpp)
target_link_libraries(fastdds_relay PRIVATE exg_fastdds_types exg_warnings)

exg_add_test(fastdds_interop_test SOURCES fastdds_interop_test.cpp LIBS exg_dds TIMEOUT 300)
target_compile_definitions(fastdds_interop_test PRIVATE FASTDDS_RELAY="$<TARGET_FILE:fastdds_relay>")
add_dependencies(fastdds_interop_test fastdds_relay exg exg_container exg_demo exg_sim exg_perception)
