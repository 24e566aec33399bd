#test_sqp : the QP solver(against a brute - force enumeration and Ipopt) and the SQP method on small
#NLPs; bench_qp : QP solve times on random and recorded horizon QPs.
if (TARGET ofn_sqp AND TARGET ofn_intoptoa_ipopt)
file(GLOB tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR} / test_ *.cpp)
    list(FILTER tests EXCLUDE REGEX "test_parallel\\.cpp$")
        ofn_test(test_sqp SOURCES ${tests} LIBS ofn::sqp ofn::intoptoa_ipopt)
#Two SQP solves at once in one process(the TSan job runs it; no lock in the SQP).
            ofn_test(test_sqp_parallel SOURCES ${CMAKE_CURRENT_SOURCE_DIR} /
                     test_parallel.cpp LIBS ofn::sqp ofn::intoptoa LABELS unit tsan)
                ofn_bench(bench_qp SOURCES ${CMAKE_CURRENT_SOURCE_DIR} / bench_qp.cpp LIBS ofn::sqp)
                    endif()
