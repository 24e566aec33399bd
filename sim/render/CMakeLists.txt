# ofn::render: off-screen OpenGL rendering with OSMesa (GL 3.3 core on llvmpipe, no display),
# PNG output, run replays. Only this module sees OSMesa.
file(GLOB render_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
ofn_library(render SOURCES ${render_sources} DEPS ofn::core PRIVATE_DEPS PkgConfig::OSMESA PNG::PNG)
target_compile_definitions(ofn_render PRIVATE GL_GLEXT_PROTOTYPES)
