# DDS Security keystores (libcrypto) for Cyclone's plugins, which Debian keeps in a
# private folder of libddsc0debian, off the loader's path: found here, named by full path.
find_package(OpenSSL REQUIRED)
find_path(EXG_DDS_SECURITY_PLUGIN_DIR libdds_security_auth.so
          PATHS /usr/lib/${CMAKE_LIBRARY_ARCHITECTURE}/libddsc0debian /usr/lib/${CMAKE_LIBRARY_ARCHITECTURE} /usr/lib
          NO_DEFAULT_PATH)
if(NOT EXG_DDS_SECURITY_PLUGIN_DIR)
  message(FATAL_ERROR "Cyclone's DDS Security plugins (libdds_security_auth.so) not found: apt-get install libddsc0debian")
endif()
add_library(exg_security SHARED documents.cpp keystore.cpp)
target_include_directories(exg_security PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_definitions(exg_security PRIVATE EXG_DDS_SECURITY_PLUGIN_DIR="${EXG_DDS_SECURITY_PLUGIN_DIR}")
target_link_libraries(exg_security PRIVATE OpenSSL::Crypto exg_warnings)
