# ofn::core: the ground floor every module uses: configuration (YAML, units, schema, defaults),
# shared types, RNG, output folders and atomic files, child processes, input files, the
# interrupt flag, PNG files (core/png.h: the one libpng wrapper). Depends on no other module.
file(GLOB core_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
ofn_library(core SOURCES ${core_sources}
            DEPS Eigen3::Eigen nlohmann_json::nlohmann_json Threads::Threads
            PRIVATE_DEPS yaml-cpp OpenSSL::Crypto PNG::PNG)
# core/version.h is generated into core's own header folder.
configure_file(${CMAKE_CURRENT_SOURCE_DIR}/version.h.in
               ${PROJECT_BINARY_DIR}/include/ofn_core/core/version.h @ONLY)
