# Driver of the plugin_example tests (cmake -P). Inputs: OFNSIM, EXAMPLE_SRC, GENERATOR,
# C_COMPILER, WORK, MODE (in_tree: INCLUDE_DIR; installed: BUILD_DIR, installed into WORK/prefix).
cmake_minimum_required(VERSION 3.25)

function(run_checked what)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${what} failed (${rc}):\n${ARGN}\n--- stdout\n${out}\n--- stderr\n${err}")
  endif()
endfunction()

file(REMOVE_RECURSE ${WORK})
file(MAKE_DIRECTORY ${WORK})
set(cfg -S ${EXAMPLE_SRC} -B ${WORK}/build -G ${GENERATOR} -DCMAKE_BUILD_TYPE=Release)
if(C_COMPILER)
  list(APPEND cfg -DCMAKE_C_COMPILER=${C_COMPILER})
endif()
if(MODE STREQUAL "installed")
  # The install rules put the header in PREFIX/include/ofnsim; the example finds it through
  # CMAKE_PREFIX_PATH without being told the folder.
  run_checked("cmake --install" ${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${WORK}/prefix)
  if(NOT EXISTS ${WORK}/prefix/include/ofnsim/guidance_plugin.h)
    message(FATAL_ERROR "cmake --install did not install include/ofnsim/guidance_plugin.h")
  endif()
  list(APPEND cfg -DCMAKE_PREFIX_PATH=${WORK}/prefix)
else()
  list(APPEND cfg -DOFNSIM_INCLUDE_DIR=${INCLUDE_DIR})
endif()
run_checked("configuring the example" ${CMAKE_COMMAND} ${cfg})
run_checked("building the example" ${CMAKE_COMMAND} --build ${WORK}/build)
set(lib ${WORK}/build/libofn_hover_goto.so)
if(NOT EXISTS ${lib})
  message(FATAL_ERROR "the example did not produce ${lib}")
endif()
if(MODE STREQUAL "installed")
  return()
endif()

# Fly it: point mass from (0, 0, 10) to the goal (40, 0, 12) after a 2 s hover.
file(WRITE ${WORK}/scenario.yaml "scene: {ground: {height: 0 m}}
vehicle: {model: point_mass}
guidance: {plugin: ${lib}, hover_time_s: 2, speed_mps: 4, accel_mps2: 1, goal: [40, 0, 12]}
mission: {start: [0, 0, 10], waypoints: [[40, 0, 12]], arrival_tolerance: 0.5 m, arrival_speed: 0.3}
run: {duration: 60 s, seed: 1, record_wall_time: false}
")
run_checked("ofnsim run" ${OFNSIM} run ${WORK}/scenario.yaml --out ${WORK}/run)
file(READ ${WORK}/run/summary.json summary)
string(JSON status GET "${summary}" status)
string(JSON ttg GET "${summary}" time_to_goal_s)
string(JSON arrived GET "${summary}" guidance example_plugin arrived)
if(NOT status STREQUAL "arrived" OR NOT arrived)
  message(FATAL_ERROR "expected status arrived and example_plugin.arrived, got:\n${summary}")
endif()
# Hover 2 s, then 40.05 m at 4 m/s with 1 m/s^2 ramps: D/v + v/a = 14.01 s of motion.
if(ttg LESS 16 OR ttg GREATER 20)
  message(FATAL_ERROR "time_to_goal_s ${ttg} outside [16, 20] s")
endif()
# The arrival event's position is within the arrival tolerance of the example's goal.
file(STRINGS ${WORK}/run/events.jsonl events)
set(found "")
foreach(line IN LISTS events)
  string(JSON type GET "${line}" type)
  if(type STREQUAL "arrived")
    set(found "${line}")
  endif()
  string(JSON src GET "${line}" source)
  if(type STREQUAL "example_go" AND NOT src STREQUAL "guidance")
    message(FATAL_ERROR "plug-in event without source guidance: ${line}")
  endif()
endforeach()
if(NOT found)
  message(FATAL_ERROR "no arrived event in events.jsonl")
endif()
foreach(i 0 1 2)
  string(JSON c${i} GET "${found}" position_m ${i})
endforeach()
# CMake has no floating-point arithmetic: awk checks |p - goal| <= 0.5 m.
execute_process(COMMAND awk "BEGIN { d = sqrt((${c0}-40)^2 + (${c1})^2 + (${c2}-12)^2); exit !(d <= 0.5) }"
                RESULT_VARIABLE far)
if(NOT far EQUAL 0)
  message(FATAL_ERROR "arrived at (${c0}, ${c1}, ${c2}), not within 0.5 m of the goal (40, 0, 12)")
endif()
# The plug-in's own log columns are in the timeseries.
file(STRINGS ${WORK}/run/timeseries.csv header LIMIT_COUNT 1)
if(NOT header MATCHES "guidance_example_phase,guidance_example_distance_to_goal_m")
  message(FATAL_ERROR "plug-in log columns missing from timeseries.csv: ${header}")
endif()
message(STATUS "example plug-in arrived at t = ${ttg} s at (${c0}, ${c1}, ${c2})")
