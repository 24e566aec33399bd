# The ofnsim command-line program. ofn_app holds the subcommands (testable); ofnsim is main().
file(GLOB app_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(REMOVE_ITEM app_sources ${CMAKE_CURRENT_SOURCE_DIR}/main.cpp)
ofn_library(app SOURCES ${app_sources} DEPS ofn::sim ofn::intoptoa ofn::baseline ofn::render CLI11::CLI11)
add_executable(ofnsim main.cpp)
target_link_libraries(ofnsim PRIVATE ofn::app)
ofn_warnings(ofnsim)
set_target_properties(ofnsim PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
install(TARGETS ofnsim)
# The mesh importer it starts (scenes/CMakeLists.txt) is built with it.
add_dependencies(ofnsim ofnsim-mesh-import)
target_compile_definitions(ofn_app PRIVATE OFN_DATA_DIR="${PROJECT_SOURCE_DIR}")
