file(GLOB tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
ofn_test(test_core SOURCES ${tests} LIBS ofn::core ZLIB::ZLIB ASAN)
