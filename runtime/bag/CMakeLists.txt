# Recording and playback. exg_mcap: the MCAP file format alone (no DDS); exg_bag: the
# recorder and player that move its messages to and from DDS.
find_package(PkgConfig REQUIRED)
pkg_check_modules(ZSTD REQUIRED IMPORTED_TARGET libzstd)
find_package(ZLIB REQUIRED)

add_library(exg_mcap SHARED mcap_writer.cpp mcap_reader.cpp)
target_include_directories(exg_mcap PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(exg_mcap PRIVATE PkgConfig::ZSTD ZLIB::ZLIB exg_warnings)

add_library(exg_bag SHARED recorder.cpp player.cpp)
target_link_libraries(exg_bag PUBLIC exg_mcap exg_graph exg_types PRIVATE exg_warnings)
