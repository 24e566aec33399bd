# One folder of tests per module; each folder's CMakeLists.txt uses ofn_test()/ofn_bench().
file(GLOB children LIST_DIRECTORIES true RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/*)
list(SORT children)
foreach(child ${children})
  if(IS_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/${child} AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${child}/CMakeLists.txt
     AND NOT child STREQUAL "fuzz")
    add_subdirectory(${child})
  endif()
endforeach()
