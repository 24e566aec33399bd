# The top floor: ofn::sim, the simulation kernel (ticks, rates, the step loop, the bus), scenario
# assembly and run outputs; sim/render (ofn::render), off-screen rendering; sim/app (ofn::app and
# the ofnsim program), the command line.
file(GLOB sim_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
ofn_library(sim SOURCES ${sim_sources}
            DEPS ofn::core ofn::scenes ofn::vehicle ofn::sensors ofn::guidance)
add_subdirectory(render)
add_subdirectory(app)
