# test_render: every test_*.cpp here; bench_render: every bench_*.cpp here.
file(GLOB tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
if(tests AND TARGET ofn_render)
  # SceneDrawables.InlineSceneIsDrawnAndOutlined passes under ASan, but in the clean-clone CI
  # runs of 2026-12-24 (session 33, two in a row, the same place in the ASan job's order)
  # LeakSanitizer's exit-time check then crashed in its own tracer ("Tracer caught signal 11:
  # addr=0x1370"); it did not happen alone, in a -j2 run of tests 280-330, in the whole ASan
  # job re-run, nor in 20 runs. The cause is not found; the test runs in job 1 (UBSan).
  ofn_test(test_render SOURCES ${tests} LIBS ofn::render ASAN
           ASAN_SKIP SceneDrawables.InlineSceneIsDrawnAndOutlined)
endif()
file(GLOB benches CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench_*.cpp)
if(benches AND TARGET ofn_render)
  ofn_bench(bench_render SOURCES ${benches} LIBS ofn::render)
endif()
