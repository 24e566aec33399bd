# test_studies: the chapter-3 study modes (guidance/studies).
file(GLOB tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
if(tests AND TARGET ofn_studies)
  ofn_test(test_studies SOURCES ${tests} LIBS ofn::studies)
endif()
