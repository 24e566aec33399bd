# test_studies: the chapter-3 study modes (guidance/studies).
file(GLOB tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
# test_closed_loop_*.cpp fly study scenarios through the simulator (ofn::app): own executable.
list(FILTER tests EXCLUDE REGEX "test_closed_loop_[^/]*\\.cpp$")
# test_fig12_end_to_end.cpp runs a whole study file (~25 s): its own executable, label slow.
list(FILTER tests EXCLUDE REGEX "test_fig12_end_to_end\\.cpp$")
# test_detector_tie.cpp compares the detector with the controller (guidance and vehicle).
list(FILTER tests EXCLUDE REGEX "test_detector_tie\\.cpp$")
if(TARGET ofn_app AND TARGET ofn_intoptoa)
  ofn_test(test_studies_detector SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/test_detector_tie.cpp
           LIBS ofn::app)
  ofn_test(test_studies_climb_matrix
           SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/test_closed_loop_climb_matrix.cpp
           LIBS ofn::app LABELS slow TIMEOUT 1800)
  ofn_test(test_studies_closed_loop
           SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/test_closed_loop_climb_limit.cpp
           LIBS ofn::app LABELS slow TIMEOUT 900)
endif()
if(tests AND TARGET ofn_studies)
  ofn_test(test_studies SOURCES ${tests} LIBS ofn::studies)
  ofn_test(test_studies_fig12 SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/test_fig12_end_to_end.cpp
           LIBS ofn::studies LABELS slow TIMEOUT 600)
endif()
