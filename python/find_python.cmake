# Looks for what the Python package (python/, docs/python.md) needs and sets
# CHARGENAV_PYTHON_FOUND: Python 3's interpreter and headers (python3-dev) and
# pybind11 (pybind11-dev). Included by the root CMakeLists.txt before its
# CHARGENAV_PYTHON option, whose default this is.
#
# NB: the interpreter is Debian's /usr/bin/python3 unless -DPython3_EXECUTABLE=...
# says otherwise: a `python3` found first on PATH may be another installation (a
# pyenv shim, a virtualenv) that does not see Debian's python3-numpy and
# python3-pytest, which the package's tests and examples use.
# NB: never under the sanitizers or the fuzz build: an ASan-instrumented extension
# needs the ASan runtime loaded before the interpreter starts (LD_PRELOAD), and the
# interpreter's own allocations then trip LeakSanitizer; the code the package calls
# is covered by the sanitizer suite's C++ tests.
set(CHARGENAV_PYTHON_FOUND OFF)
if(CHARGENAV_SANITIZE OR CHARGENAV_FUZZ)
  return()
endif()
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "The Python 3 interpreter the chargenav package is built for")
endif()
find_package(Python3 3.8 QUIET COMPONENTS Interpreter Development.Module)
if(NOT Python3_FOUND)
  message(STATUS "chargenav: Python package off (no Python 3 interpreter with headers: apt-get install python3-dev)")
  return()
endif()
find_package(pybind11 2.6 CONFIG QUIET)
if(NOT pybind11_FOUND)
  message(STATUS "chargenav: Python package off (pybind11 not found: apt-get install pybind11-dev)")
  return()
endif()
set(CHARGENAV_PYTHON_FOUND ON)
