add_library(exg_dds SHARED error.cpp qos.cpp participant.cpp executor.cpp service.cpp cdr_take.cpp shared_memory.cpp)
target_include_directories(exg_dds PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(exg_dds PUBLIC exg_types CycloneDDS::ddsc spdlog::spdlog Threads::Threads PRIVATE exg_security exg_warnings)
# Cyclone's shared-memory header (dds/ddsi/ddsi_shm_transport.h) includes iceoryx's C
# binding, which Cyclone's package brings (cdr_take.cpp reads chunks that came that way).
target_link_libraries(exg_dds PRIVATE iceoryx_binding_c::iceoryx_binding_c)
