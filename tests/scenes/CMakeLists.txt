# test_scenes: every test_*.cpp here; bench_scenes: every bench_*.cpp here.
file(GLOB tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
if(tests AND TARGET ofn_scenes)
  ofn_test(test_scenes SOURCES ${tests} LIBS ofn::scenes ASAN)
endif()
