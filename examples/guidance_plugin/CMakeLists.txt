# An out-of-tree ofnsim guidance plug-in: hover, then fly a straight line to the goal.
#
# It needs only the plug-in interface header, ofnsim/guidance_plugin.h (a C ABI, no library to
# link). Point the build at the header in either way:
#   cmake -S . -B build -DOFNSIM_INCLUDE_DIR=/path/to/ofnsim/guidance/include
#   cmake -S . -B build -DCMAKE_PREFIX_PATH=/where/ofnsim/was/installed    (after cmake --install)
# and load the result with `guidance: {plugin: /abs/path/to/build/libofn_hover_goto.so}`.
cmake_minimum_required(VERSION 3.16)
project(ofnsim_example_guidance VERSION 1.0 LANGUAGES C)

find_path(OFNSIM_INCLUDE_DIR ofnsim/guidance_plugin.h
          DOC "folder holding ofnsim/guidance_plugin.h (the source's guidance/include, or PREFIX/include)")
if(NOT OFNSIM_INCLUDE_DIR)
  message(FATAL_ERROR "ofnsim/guidance_plugin.h not found: set OFNSIM_INCLUDE_DIR to ofnsim's "
                      "guidance/include folder, or CMAKE_PREFIX_PATH to ofnsim's install prefix")
endif()
message(STATUS "ofnsim plug-in header: ${OFNSIM_INCLUDE_DIR}/ofnsim/guidance_plugin.h")

# MODULE: a library meant for dlopen, not for linking.
add_library(ofn_hover_goto MODULE hover_goto.c)
set_target_properties(ofn_hover_goto PROPERTIES PREFIX "lib" C_STANDARD 99 C_STANDARD_REQUIRED ON
                                                C_VISIBILITY_PRESET hidden)
target_include_directories(ofn_hover_goto PRIVATE ${OFNSIM_INCLUDE_DIR})
target_compile_options(ofn_hover_goto PRIVATE -Wall -Wextra -Wpedantic -Werror)
find_library(MATH_LIBRARY m)
if(MATH_LIBRARY)
  target_link_libraries(ofn_hover_goto PRIVATE ${MATH_LIBRARY})
endif()
