# The chapter-3 flight modes of the INTOPTOA plug-in (guidance/intoptoa/modes):
# test_modes (parameters, base legs) and test_modes_run (end to end through the simulator:
# scenes/modes/*.yaml flown by the RMAX; the terrain-following runs are in test_modes_run_slow).
if(TARGET ofn_intoptoa)
  ofn_test(test_modes SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/test_modes.cpp LIBS ofn::intoptoa ASAN)
endif()
if(TARGET ofn_app AND TARGET ofn_intoptoa)
  ofn_test(test_modes_run SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/test_modes_run.cpp
           ${CMAKE_CURRENT_SOURCE_DIR}/run_util.cpp LIBS ofn::app)
  ofn_test(test_modes_run_slow SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/test_modes_run_slow.cpp
           ${CMAKE_CURRENT_SOURCE_DIR}/run_util.cpp LIBS ofn::app LABELS slow TIMEOUT 600)
endif()
