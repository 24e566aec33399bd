# The architecture as the build enforces it (docs/architecture.md):
# - ArchitectureDocs.ModuleGraphIsTheBuilds: the module table in docs/architecture.md is the
#   build's own (build/module_graph.md, written by ofn_write_module_graph at configure time).
# - Layering.UndeclaredIncludeFailsToCompile: a library that does not link ofn::sensors cannot
#   include "sensors/lidar.h" (headers are seen only through the linked libraries' staging
#   folders); the probe must fail to compile, and a probe that links it must compile.
# - Architecture.OneProcessSpawner: core/process.cpp is the only source file that forks, execs,
#   spawns, popens or calls system(), in ofnsim and in the tests.
add_test(NAME ArchitectureDocs.ModuleGraphIsTheBuilds
         COMMAND ${CMAKE_COMMAND} -DGRAPH=${PROJECT_BINARY_DIR}/module_graph.md
                 -DDOC=${PROJECT_SOURCE_DIR}/docs/architecture.md
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/check_graph.cmake)
set_tests_properties(ArchitectureDocs.ModuleGraphIsTheBuilds PROPERTIES LABELS unit)
add_test(NAME Architecture.OneProcessSpawner
         COMMAND ${CMAKE_COMMAND} -DSRC=${PROJECT_SOURCE_DIR}
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/check_spawn.cmake)
set_tests_properties(Architecture.OneProcessSpawner PROPERTIES LABELS unit)

add_library(layering_probe_undeclared OBJECT EXCLUDE_FROM_ALL probe_includes_lidar.cpp)
target_link_libraries(layering_probe_undeclared PRIVATE ofn::vehicle)
add_library(layering_probe_declared OBJECT EXCLUDE_FROM_ALL probe_includes_lidar.cpp)
target_link_libraries(layering_probe_declared PRIVATE ofn::sensors)
add_test(NAME Layering.UndeclaredIncludeFailsToCompile
         COMMAND ${CMAKE_COMMAND} --build ${PROJECT_BINARY_DIR} --target layering_probe_undeclared)
set_tests_properties(Layering.UndeclaredIncludeFailsToCompile PROPERTIES WILL_FAIL TRUE LABELS unit)
add_test(NAME Layering.DeclaredIncludeCompiles
         COMMAND ${CMAKE_COMMAND} --build ${PROJECT_BINARY_DIR} --target layering_probe_declared)
set_tests_properties(Layering.DeclaredIncludeCompiles PROPERTIES LABELS unit)
