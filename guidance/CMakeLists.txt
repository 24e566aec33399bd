# ofn::guidance: the plug-in interface (include/ofnsim/guidance_plugin.h), the plug-in host and
# loader, and the waypoint follower. INTOPTOA lives in intoptoa/ as its own libraries:
#   ofn::nlp            the solver-independent NLP interface (intoptoa/nlp.h) and the one
#                       derivative layer, hyper-dual numbers (intoptoa/hyperdual.h); header only
#   ofn::perception     obstacle grid, cuboid database, global path (intoptoa/perception)
#   ofn::intoptoa_ipopt the Ipopt adapter, the only code that sees Ipopt (intoptoa/ipopt)
#   ofn::sqp            the dense SQP and Goldfarb–Idnani QP solvers (sqp/); Eigen and nlp.h only
#   ofn::bspline        the B-spline basis (intoptoa/bspline.cpp), shared with the studies
#   ofn::chapter3       the chapter-3 optimal-control core (studies/: multi-phase OCP,
#                       time-optimal and terrain-following solves, references)
#   ofn::intoptoa       horizon problem, climb-limit detector, waypoints, the plug-in and its
#                       chapter-3 flight modes (intoptoa/modes, on ofn::chapter3)
#   ofn::baseline       the offline time-optimal baseline of the benchmark scenes (baseline/)
#   ofn::studies        the study scenarios (studies/runner.cpp) and `ofnstudies`
file(GLOB guidance_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
ofn_library(guidance SOURCES ${guidance_sources} DEPS ofn::core ${CMAKE_DL_LIBS})
target_include_directories(ofn_guidance PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
install(FILES include/ofnsim/guidance_plugin.h DESTINATION include/ofnsim)

ofn_library(nlp INTERFACE HEADERS intoptoa/nlp.h intoptoa/hyperdual.h)
file(GLOB perception_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/intoptoa/perception/*.cpp)
# height_map.h, the height-map interface the grid implements and the horizon problem reads, is
# the perception library's.
file(GLOB perception_headers CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/intoptoa/perception/*.h)
list(APPEND perception_headers ${CMAKE_CURRENT_SOURCE_DIR}/intoptoa/height_map.h)
ofn_library(perception SOURCES ${perception_sources} HEADERS ${perception_headers}
            DEPS ofn::core ofn::guidance)
file(GLOB ipopt_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/intoptoa/ipopt/*.cpp)
file(GLOB ipopt_headers CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/intoptoa/ipopt/*.h)
ofn_library(intoptoa_ipopt SOURCES ${ipopt_sources} HEADERS ${ipopt_headers}
            DEPS ofn::core ofn::nlp PRIVATE_DEPS PkgConfig::IPOPT)
file(GLOB sqp_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/sqp/*.cpp)
file(GLOB sqp_headers CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/sqp/*.h)
ofn_library(sqp SOURCES ${sqp_sources} HEADERS ${sqp_headers} DEPS Eigen3::Eigen ofn::nlp)
ofn_library(bspline SOURCES intoptoa/bspline.cpp HEADERS intoptoa/bspline.h DEPS ofn::core)
# the chapter-3 core and studies (docs/studies.md); ofn::intoptoa's flight modes use the core
add_subdirectory(studies)

file(GLOB intoptoa_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/intoptoa/*.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/intoptoa/modes/*.cpp)
list(REMOVE_ITEM intoptoa_sources ${CMAKE_CURRENT_SOURCE_DIR}/intoptoa/bspline.cpp)
file(GLOB intoptoa_headers CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/intoptoa/*.h
     ${CMAKE_CURRENT_SOURCE_DIR}/intoptoa/modes/*.h)
list(REMOVE_ITEM intoptoa_headers ${CMAKE_CURRENT_SOURCE_DIR}/intoptoa/bspline.h
     ${CMAKE_CURRENT_SOURCE_DIR}/intoptoa/nlp.h ${CMAKE_CURRENT_SOURCE_DIR}/intoptoa/hyperdual.h ${CMAKE_CURRENT_SOURCE_DIR}/intoptoa/height_map.h)
ofn_library(intoptoa SOURCES ${intoptoa_sources} HEADERS ${intoptoa_headers}
            DEPS ofn::core ofn::guidance ofn::nlp ofn::bspline ofn::perception
                 ofn::intoptoa_ipopt ofn::sqp ofn::chapter3)

file(GLOB baseline_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/baseline/*.cpp)
file(GLOB baseline_headers CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/baseline/*.h)
ofn_library(baseline SOURCES ${baseline_sources} HEADERS ${baseline_headers}
            DEPS ofn::core ofn::nlp ofn::scenes ofn::intoptoa ofn::perception ofn::intoptoa_ipopt)
