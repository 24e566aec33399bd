# test_benchmark: `ofnsim bench` end to end with the full stack (RMAX, adaptive controller,
# LIDAR, grid, cuboids, global path, INTOPTOA) on the six benchmark cases. Slow (about a minute
# on two cores), so labelled slow: not in the sanitizer job. ImagesAreMadeAndLinkedFromTheReport
# flies case 2 with images on (about 9 s) and checks the links of bench.md.
ofn_test(test_benchmark SOURCES test_benchmark.cpp LIBS ofn::app LABELS slow TIMEOUT 900)
target_include_directories(test_benchmark PRIVATE ${CMAKE_SOURCE_DIR}/tests/sim)
