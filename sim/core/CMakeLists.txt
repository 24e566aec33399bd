# ofn::core: configuration, units, shared types, RNG, atomic files. Depends on no other module.
configure_file(${CMAKE_CURRENT_SOURCE_DIR}/version.h.in ${PROJECT_BINARY_DIR}/generated/sim/core/version.h @ONLY)
file(GLOB core_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
ofn_library(core SOURCES ${core_sources}
            DEPS Eigen3::Eigen nlohmann_json::nlohmann_json Threads::Threads
            PRIVATE_DEPS yaml-cpp)
