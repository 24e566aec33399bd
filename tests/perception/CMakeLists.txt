# test_perception: every test_*.cpp here; bench_perception: every bench_*.cpp here.
file(GLOB tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
if(tests AND TARGET ofn_perception)
  ofn_test(test_perception SOURCES ${tests} LIBS ofn::perception)
endif()
file(GLOB benches CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench_*.cpp)
if(benches AND TARGET ofn_perception)
  ofn_bench(bench_perception SOURCES ${benches} LIBS ofn::perception)
endif()
