# ofn::vehicle: point-mass model, RMAX-class helicopter, engine, actuators, adaptive controller.
file(GLOB vehicle_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
ofn_library(vehicle SOURCES ${vehicle_sources}
            DEPS ofn::core PRIVATE_DEPS SUNDIALS::arkode SUNDIALS::nvecserial)
