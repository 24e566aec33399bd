# test_vehicle: every test_*.cpp here; bench_vehicle: every bench_*.cpp here.
file(GLOB tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
if(tests AND TARGET ofn_vehicle)
  ofn_test(test_vehicle SOURCES ${tests} LIBS ofn::vehicle ASAN)
endif()
file(GLOB benches CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench_*.cpp)
if(benches AND TARGET ofn_vehicle)
  ofn_bench(bench_vehicle SOURCES ${benches} LIBS ofn::vehicle)
endif()
