# test_sqp: the QP solver (against a brute-force enumeration and Ipopt) and the SQP method on small
# NLPs. test_sqp_parallel: two SQP solves, and two threaded SQP planners, at once in one process
# (label tsan: scripts/tsan.sh runs it under ThreadSanitizer; the SQP takes no lock).
# bench_qp: QP solve times at the horizon problem's size.
if(TARGET ofn_sqp AND TARGET ofn_intoptoa_ipopt)
  ofn_test(test_sqp SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/test_qp.cpp
                            ${CMAKE_CURRENT_SOURCE_DIR}/test_sqp.cpp
           LIBS ofn::sqp ofn::intoptoa_ipopt ASAN)
endif()
if(TARGET ofn_sqp AND TARGET ofn_intoptoa)
  ofn_test(test_sqp_parallel SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/test_parallel.cpp
           LIBS ofn::intoptoa LABELS tsan)
endif()
if(TARGET ofn_sqp)
  ofn_bench(bench_qp SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/bench_qp.cpp LIBS ofn::sqp)
endif()
if(TARGET ofn_app AND TARGET ofn_sqp)
  ofn_test(test_sqp_bench SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/test_sqp_bench.cpp LIBS ofn::app
           LABELS tsan)
endif()
