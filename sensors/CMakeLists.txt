# ofn::sensors: 2D scanning LIDAR over the scene's Bullet world, navigation sensor, fault models.
file(GLOB sensors_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
ofn_library(sensors SOURCES ${sensors_sources} DEPS ofn::core ofn::scenes)
