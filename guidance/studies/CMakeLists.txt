# ofn::studies: the thesis's chapter-3 preliminary studies (time-optimal avoidance, p-norm
# obstacles, terminal manifolds, terrain following) on the INTOPTOA B-spline/Ipopt machinery,
# and `ofnstudies`, which runs one study scenario (scripts/studies.sh runs them all).
if(NOT TARGET ofn_intoptoa OR NOT TARGET ofn_intoptoa_ipopt)
  return()
endif()
ofn_library(studies
            SOURCES ocp.cpp spline1d.cpp time_optimal.cpp terrain.cpp runner.cpp
            DEPS ofn::core ofn::intoptoa ofn::intoptoa_ipopt nlohmann_json::nlohmann_json)
add_executable(ofnstudies ofnstudies_main.cpp)
target_link_libraries(ofnstudies PRIVATE ofn::studies)
ofn_warnings(ofnstudies)
set_target_properties(ofnstudies PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
