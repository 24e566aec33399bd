# ofn::chapter3: the chapter-3 optimal-control core on the B-spline/Ipopt machinery: the
# multi-phase OCP, the time-optimal (Eq. 68-78) and terrain-following (Eq. 79-82) solves and the
# high-resolution references. ofn::intoptoa's flight modes (guidance/intoptoa/modes) use it.
# ofn::studies: the study scenarios on top of it (runner.cpp), and `ofnstudies`, which runs one
# study scenario (scripts/studies.sh runs them all).
ofn_library(chapter3
            SOURCES ocp.cpp spline1d.cpp time_optimal.cpp reference.cpp terrain.cpp
            HEADERS ocp.h spline1d.h reference.h terrain.h studies.h
            DEPS ofn::core ofn::nlp ofn::bspline ofn::intoptoa_ipopt nlohmann_json::nlohmann_json)
ofn_library(studies SOURCES runner.cpp HEADERS runner.h DEPS ofn::chapter3)
add_executable(ofnstudies ofnstudies_main.cpp)
target_link_libraries(ofnstudies PRIVATE ofn::studies)
ofn_warnings(ofnstudies)
set_target_properties(ofnstudies PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
