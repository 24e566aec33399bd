# ofn::scenes: scene description, scene files, meshes (assimp), Bullet collision world, queries.
# Only scenes and sensors see Bullet.
file(GLOB scenes_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
ofn_library(scenes SOURCES ${scenes_sources} DEPS ofn::core ofn_bullet
            PRIVATE_DEPS assimp::assimp)

# ofnsim-mesh-import: the helper program load_mesh_file starts to run assimp in a process of
# its own (scenes/mesh_import/main.cpp). Built next to ofnsim and installed with it; the
# library also knows the build tree's copy, for the programs of the build tree that are not
# next to it (tests, fuzz targets, benchmarks, the Python module).
add_executable(ofnsim-mesh-import mesh_import/main.cpp)
target_link_libraries(ofnsim-mesh-import PRIVATE ofn::scenes)
ofn_warnings(ofnsim-mesh-import)
set_target_properties(ofnsim-mesh-import PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
install(TARGETS ofnsim-mesh-import)
target_compile_definitions(
  ofn_scenes PRIVATE OFN_MESH_IMPORTER_BUILD_PATH="${PROJECT_BINARY_DIR}/ofnsim-mesh-import")
