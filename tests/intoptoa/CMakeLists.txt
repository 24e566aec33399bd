# test_intoptoa: every test_*.cpp here; bench_intoptoa: every bench_*.cpp here.
file(GLOB tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
if(tests AND TARGET ofn_intoptoa)
  ofn_test(test_intoptoa SOURCES ${tests} LIBS ofn::intoptoa)
endif()
file(GLOB benches CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench_*.cpp)
if(benches AND TARGET ofn_intoptoa)
  ofn_bench(bench_intoptoa SOURCES ${benches} LIBS ofn::intoptoa)
endif()
