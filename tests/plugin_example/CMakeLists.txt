# The example out-of-tree guidance plug-in (examples/guidance_plugin): at test time it is
# configured and built with cmake in a scratch folder of this build, against the in-tree header
# (and, in the second test, against the header installed by `cmake --install` into a scratch
# prefix), then flown by the built `ofnsim run`. No network; a C compiler is all it needs.
set(example_src ${PROJECT_SOURCE_DIR}/examples/guidance_plugin)
set(common_args -DOFNSIM=$<TARGET_FILE:ofnsim> -DEXAMPLE_SRC=${example_src}
                -DGENERATOR=${CMAKE_GENERATOR} -DC_COMPILER=${CMAKE_C_COMPILER})
add_test(NAME plugin_example.BuildsAgainstInTreeHeaderAndFliesToItsGoal
         COMMAND ${CMAKE_COMMAND} ${common_args} -DMODE=in_tree
                 -DINCLUDE_DIR=${PROJECT_SOURCE_DIR}/guidance/include
                 -DWORK=${CMAKE_CURRENT_BINARY_DIR}/in_tree -P ${CMAKE_CURRENT_SOURCE_DIR}/run_example.cmake)
add_test(NAME plugin_example.BuildsAgainstInstalledHeader
         COMMAND ${CMAKE_COMMAND} ${common_args} -DMODE=installed -DBUILD_DIR=${PROJECT_BINARY_DIR}
                 -DWORK=${CMAKE_CURRENT_BINARY_DIR}/installed -P ${CMAKE_CURRENT_SOURCE_DIR}/run_example.cmake)
set_tests_properties(plugin_example.BuildsAgainstInTreeHeaderAndFliesToItsGoal
                     plugin_example.BuildsAgainstInstalledHeader
                     PROPERTIES LABELS "plugin;e2e" TIMEOUT 300)
