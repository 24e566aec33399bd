# ofn::guidance: the plug-in interface (include/ofnsim/guidance_plugin.h), the plug-in host and
# loader, and the waypoint follower. INTOPTOA lives in intoptoa/ as its own libraries:
#   ofn::perception     obstacle grid, cuboid database, global path (intoptoa/perception)
#   ofn::intoptoa_ipopt the Ipopt adapter, the only code that sees Ipopt (intoptoa/ipopt)
#   ofn::bspline        the B-spline basis (intoptoa/bspline.cpp), shared with the studies
#   ofn::chapter3       the chapter-3 optimal-control core (studies/: multi-phase OCP,
#                       time-optimal and terrain-following solves, references)
#   ofn::sqp            the dense SQP and Goldfarb–Idnani QP solvers (sqp/); Eigen and nlp.h only
#   ofn::intoptoa       horizon problem, climb-limit detector, waypoints, the plug-in and its
#                       chapter-3 flight modes (intoptoa/modes, on ofn::chapter3)
file(GLOB guidance_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
if(NOT guidance_sources)
  return()
endif()
ofn_library(guidance SOURCES ${guidance_sources} DEPS ofn::core ${CMAKE_DL_LIBS})
target_include_directories(ofn_guidance PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
install(FILES include/ofnsim/guidance_plugin.h DESTINATION include/ofnsim)

file(GLOB perception_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/intoptoa/perception/*.cpp)
if(perception_sources)
  ofn_library(perception SOURCES ${perception_sources} DEPS ofn::core ofn::guidance)
endif()
file(GLOB ipopt_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/intoptoa/ipopt/*.cpp)
if(ipopt_sources)
  ofn_library(intoptoa_ipopt SOURCES ${ipopt_sources} DEPS ofn::core PRIVATE_DEPS PkgConfig::IPOPT)
endif()
file(GLOB sqp_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/sqp/*.cpp)
if(sqp_sources)
  ofn_library(sqp SOURCES ${sqp_sources} DEPS Eigen3::Eigen)
endif()
file(GLOB intoptoa_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/intoptoa/*.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/intoptoa/modes/*.cpp)
set(bspline_source ${CMAKE_CURRENT_SOURCE_DIR}/intoptoa/bspline.cpp)
if(EXISTS ${bspline_source})
  list(REMOVE_ITEM intoptoa_sources ${bspline_source})
  ofn_library(bspline SOURCES ${bspline_source} DEPS ofn::core)
endif()
# the chapter-3 core and studies (docs/studies.md); ofn::intoptoa's flight modes use the core
add_subdirectory(studies)
if(intoptoa_sources)
  set(intoptoa_deps ofn::core ofn::guidance)
  foreach(t bspline perception intoptoa_ipopt sqp chapter3)
    if(TARGET ofn_${t})
      list(APPEND intoptoa_deps ofn::${t})
    endif()
  endforeach()
  ofn_library(intoptoa SOURCES ${intoptoa_sources} DEPS ${intoptoa_deps})
endif()
# ofn::baseline: the offline time-optimal baseline of the benchmark scenes (guidance/baseline)
file(GLOB baseline_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/baseline/*.cpp)
if(baseline_sources AND TARGET ofn_intoptoa)
  ofn_library(baseline SOURCES ${baseline_sources}
              DEPS ofn::core ofn::scenes ofn::intoptoa ofn::perception ofn::intoptoa_ipopt)
endif()

