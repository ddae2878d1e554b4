# Finds pybind11 and the interpreter for the Python package; turns WRISTLAB_PYTHON off (with a
# note) when pybind11 is missing. Debian's interpreter is the default: another python3 first
# on PATH would not see Debian's python3-numpy.
if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "The interpreter the Python package is built for")
endif()
set(PYBIND11_FINDPYTHON ON)
find_package(Python COMPONENTS Interpreter Development.Module)
if(Python_FOUND)
  find_package(pybind11 CONFIG)
endif()
if(pybind11_FOUND)
  set(CMAKE_POSITION_INDEPENDENT_CODE ON)
  message(STATUS "wristlab: Python package for ${Python_EXECUTABLE} (pybind11 ${pybind11_VERSION})")
else()
  message(STATUS "wristlab: no pybind11 (or no Python development files): the Python package is not built")
  set(WRISTLAB_PYTHON OFF)
endif()
