# test_render: every test_*.cpp here; bench_render: every bench_*.cpp here.
file(GLOB tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
if(tests AND TARGET ofn_render)
  ofn_test(test_render SOURCES ${tests} LIBS ofn::render ASAN)
endif()
file(GLOB benches CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench_*.cpp)
if(benches AND TARGET ofn_render)
  ofn_bench(bench_render SOURCES ${benches} LIBS ofn::render)
endif()
