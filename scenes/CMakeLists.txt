# ofn::scenes: scene description, scene files, meshes (assimp), Bullet collision world, queries.
# Only scenes and sensors see Bullet.
file(GLOB scenes_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
ofn_library(scenes SOURCES ${scenes_sources} DEPS ofn::core ofn_bullet
            PRIVATE_DEPS assimp::assimp)
