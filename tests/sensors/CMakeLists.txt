# test_sensors: every test_*.cpp here; bench_sensors: every bench_*.cpp here.
file(GLOB tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
if(tests AND TARGET ofn_sensors)
  ofn_test(test_sensors SOURCES ${tests} LIBS ofn::sensors ASAN)
endif()
file(GLOB benches CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench_*.cpp)
if(benches AND TARGET ofn_sensors)
  ofn_bench(bench_sensors SOURCES ${benches} LIBS ofn::sensors)
endif()
