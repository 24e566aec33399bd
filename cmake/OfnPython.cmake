# Finds what the Python package needs (Debian: python3-dev, python3-numpy, pybind11-dev) and sets
# the option OFN_PYTHON, on by default when everything is there. Debian's interpreter
# /usr/bin/python3 is preferred over the PATH's (a pyenv python3 may lack numpy); pass
# -DPython3_EXECUTABLE=... to choose another.
set(ofn_python_default OFF)
if(NOT OFN_ASAN_SUBSET AND NOT OFN_SANITIZE MATCHES "address|thread")
  if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "Python interpreter of the package")
  endif()
  find_package(Python3 3.9 QUIET COMPONENTS Interpreter Development.Module Development.Embed NumPy)
  if(Python3_FOUND)
    find_package(pybind11 2.6 CONFIG QUIET)
  endif()
  if(Python3_FOUND AND Python3_NumPy_FOUND AND pybind11_FOUND)
    set(ofn_python_default ON)
  endif()
endif()
option(OFN_PYTHON "Build the Python package ofnsim (python/; needs pybind11, numpy)"
       ${ofn_python_default})
if(OFN_PYTHON)
  find_package(Python3 3.9 REQUIRED COMPONENTS Interpreter Development.Module Development.Embed NumPy)
  find_package(pybind11 2.6 CONFIG REQUIRED)
  message(STATUS "ofnsim Python package: ${Python3_EXECUTABLE} (${Python3_VERSION}), pybind11 "
                 "${pybind11_VERSION}")
endif()
