# test_perception: every test_*.cpp here; bench_perception: every bench_*.cpp here.
# test_scene_flight.cpp flies the project's LIDAR over its scenes; it is built only when
# ofn::sensors and ofn::scenes exist.
file(GLOB tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
set(perception_test_libs ofn::perception)
if(TARGET ofn_sensors AND TARGET ofn_scenes)
  list(APPEND perception_test_libs ofn::sensors ofn::scenes)
else()
  list(FILTER tests EXCLUDE REGEX "test_scene_flight\\.cpp$")
endif()
# test_run_logs.cpp flies a scene through the simulator (ofn::app): its own executable.
list(FILTER tests EXCLUDE REGEX "test_run_logs\\.cpp$")
if(TARGET ofn_app AND TARGET ofn_intoptoa)
  ofn_test(test_perception_run SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/test_run_logs.cpp LIBS ofn::app)
endif()
if(tests AND TARGET ofn_perception)
  ofn_test(test_perception SOURCES ${tests} LIBS ${perception_test_libs} ASAN)
endif()
file(GLOB benches CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench_*.cpp)
if(benches AND TARGET ofn_perception)
  ofn_bench(bench_perception SOURCES ${benches} LIBS ofn::perception)
endif()
