add_library(exg_dds SHARED error.cpp qos.cpp participant.cpp executor.cpp service.cpp cdr_take.cpp)
target_include_directories(exg_dds PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(exg_dds PUBLIC exg_types CycloneDDS::ddsc spdlog::spdlog Threads::Threads PRIVATE exg_security exg_warnings)
