# ofn::render: off-screen OpenGL rendering with OSMesa (GL 3.3 core on llvmpipe, no display),
# PNG output, run replays, scene drawables. Only this module sees OSMesa.
file(GLOB render_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
# libOSMesa is not linked: gl_api.cpp loads it with dlopen() when the first Renderer is made
# (linking it cost every ofnsim process ~70 ms of start-up relocating libLLVM; see gl_api.h).
# Only its headers (include directories) are used at build time.
ofn_library(render SOURCES ${render_sources} DEPS ofn::core ofn::scenes
            PRIVATE_DEPS nlohmann_json::nlohmann_json ${CMAKE_DL_LIBS})
target_include_directories(ofn_render PRIVATE ${OSMESA_INCLUDE_DIRS})
target_compile_definitions(ofn_render PRIVATE GL_GLEXT_PROTOTYPES)
