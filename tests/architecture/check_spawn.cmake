# Checks that core/process.cpp is the only C/C++ file of the source tree (SRC) that starts a
# process: no fork, vfork, posix_spawn, exec*, popen or system call anywhere else, in ofnsim or
# in its tests (docs/architecture.md: core::start_process is the one way).
set(call_regex "(^|[^A-Za-z0-9_])(v?fork|posix_spawnp?|popen|system|exec[lv]p?e?)[ \t]*\\(")
set(found "")
foreach(dir core sim guidance vehicle sensors scenes scripts tests python examples)
  file(GLOB_RECURSE files ${SRC}/${dir}/*.c ${SRC}/${dir}/*.cc ${SRC}/${dir}/*.cpp
       ${SRC}/${dir}/*.h ${SRC}/${dir}/*.hpp)
  foreach(f ${files})
    file(RELATIVE_PATH rel ${SRC} ${f})
    if(rel STREQUAL "core/process.cpp")
      continue()
    endif()
    file(STRINGS ${f} hits REGEX "${call_regex}")
    foreach(h ${hits})
      string(STRIP "${h}" h)
      string(APPEND found "\n  ${rel}: ${h}")
    endforeach()
  endforeach()
endforeach()
if(found)
  message(FATAL_ERROR "processes started outside core/process.cpp (use core::start_process, "
                      "core::run_process or core::run_process_capture):${found}")
endif()
