# ofn::sim: the simulation kernel (ticks, rates, step loop, bus), scenario assembly, run outputs.
# sim/render: off-screen rendering (ofn::render). sim/app: the ofnsim CLI.
file(GLOB sim_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
set(sim_deps ofn::core ofn::scenes ofn::vehicle ofn::guidance)
if(TARGET ofn_sensors)
  list(APPEND sim_deps ofn::sensors)
endif()
ofn_library(sim SOURCES ${sim_sources} DEPS ${sim_deps})
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/render/CMakeLists.txt)
  add_subdirectory(render)
endif()
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/app/CMakeLists.txt)
  add_subdirectory(app)
endif()
