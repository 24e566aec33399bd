# test_intoptoa: every test_*.cpp here; bench_intoptoa: every bench_*.cpp here but
# bench_solvers.cpp, which is its own program.
# test_solves_run.cpp flies a scene through the simulator (ofn::app) and reads the run back with
# the renderer's loader: its own executable, test_intoptoa_run.
file(GLOB tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
list(FILTER tests EXCLUDE REGEX "test_solves_run\\.cpp$")
if(tests AND TARGET ofn_intoptoa)
  # Left out of the ASan subset: the whole climb over a LIDAR-seen wall (~50 s under ASan;
  # PlannerGuess.FliesOverTheWallFromTheGlobalPathGuess flies the same planner over a wall
  # there) and the second of the two failing-solve runs (the same solves as the first, with
  # max_plan_age 0).
  ofn_test(test_intoptoa SOURCES ${tests} LIBS ofn::intoptoa ASAN
           ASAN_SKIP IntoptoaPlugin.ClimbsOverAWallSeenByLidar
                     PlannerFallback.MaxPlanAgeZeroKeepsTheOldBehaviour)
endif()
if(TARGET ofn_app AND TARGET ofn_intoptoa)
  ofn_test(test_intoptoa_run SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/test_solves_run.cpp LIBS ofn::app)
endif()
file(GLOB benches CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench_*.cpp)
list(FILTER benches EXCLUDE REGEX "bench_solvers\\.cpp$")
if(benches AND TARGET ofn_intoptoa)
  ofn_bench(bench_intoptoa SOURCES ${benches} LIBS ofn::intoptoa)
endif()
# bench_solvers: the recorded problem corpus solved by each backend (docs/intoptoa.md).
if(TARGET ofn_intoptoa)
  ofn_bench(bench_solvers SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/bench_solvers.cpp LIBS ofn::intoptoa)
endif()
