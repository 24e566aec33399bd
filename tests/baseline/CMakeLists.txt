# test_baseline: the offline time-optimal baseline (guidance/baseline), fast tests (test_*.cpp);
# test_baseline_slow: the six benchmark scenes re-solved (slow_*.cpp, label "slow").
file(GLOB tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
if(tests AND TARGET ofn_baseline)
  ofn_test(test_baseline SOURCES ${tests} LIBS ofn::baseline ofn::app ASAN)
endif()
file(GLOB slow_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/slow_*.cpp)
if(slow_tests AND TARGET ofn_baseline)
  ofn_test(test_baseline_slow SOURCES ${slow_tests} LIBS ofn::baseline LABELS slow)
endif()
