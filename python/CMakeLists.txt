# The Python package `chargenav` (docs/python.md): a pybind11 extension
# (chargenav._chargenav, the sources in src/) and a small pure-Python layer
# (chargenav/__init__.py: exceptions, docstrings, helpers).
#
# Built into ${CMAKE_BINARY_DIR}/python/chargenav, so PYTHONPATH=build/python makes
# it importable without installing; `cmake --install` puts it where the interpreter
# it was built for looks (CHARGENAV_PYTHON_INSTALL_DIR, relative to the prefix).
if(NOT CHARGENAV_PYTHON_FOUND)
  message(FATAL_ERROR "CHARGENAV_PYTHON=ON needs Python 3 with headers and pybind11 "
                      "(apt-get install python3-dev pybind11-dev) and no sanitizer build (python/find_python.cmake)")
endif()

# NB: the extension is a shared object, so the static libraries it links must be
# position independent. -fno-semantic-interposition keeps the code what -fPIE (the
# default of Debian's GCC) gives: calls between a library's own functions stay direct
# and inlinable, as in the CLI.
set_property(TARGET ${CHARGENAV_MODULES} PROPERTY POSITION_INDEPENDENT_CODE ON)
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  foreach(m IN LISTS CHARGENAV_MODULES)
    get_target_property(type ${m} TYPE)
    if(NOT type STREQUAL "INTERFACE_LIBRARY")
      target_compile_options(${m} PRIVATE -fno-semantic-interposition)
    endif()
  endforeach()
endif()

set(CHARGENAV_PYTHON_BUILD_DIR ${PROJECT_BINARY_DIR}/python)
file(GLOB py_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
# NB: NO_EXTRAS: no link-time optimisation of the module (it would re-optimise the
# static libraries at every link for nothing measurable; bench/python_plan.py).
pybind11_add_module(chargenav_python MODULE NO_EXTRAS ${py_srcs})
set_target_properties(chargenav_python PROPERTIES
  OUTPUT_NAME _chargenav
  LIBRARY_OUTPUT_DIRECTORY ${CHARGENAV_PYTHON_BUILD_DIR}/chargenav)
target_link_libraries(chargenav_python PRIVATE chargenav::chargenav)
target_compile_options(chargenav_python PRIVATE ${CHARGENAV_WARNINGS})
target_compile_definitions(chargenav_python PRIVATE CHARGENAV_VERSION="${PROJECT_VERSION}")

# The pure-Python files, copied beside the extension at build time.
file(GLOB py_files CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/chargenav/*.py ${CMAKE_CURRENT_SOURCE_DIR}/chargenav/*.pyi
     ${CMAKE_CURRENT_SOURCE_DIR}/chargenav/py.typed)
set(py_copies "")
foreach(f IN LISTS py_files)
  get_filename_component(n ${f} NAME)
  set(out ${CHARGENAV_PYTHON_BUILD_DIR}/chargenav/${n})
  add_custom_command(OUTPUT ${out} COMMAND ${CMAKE_COMMAND} -E copy_if_different ${f} ${out} DEPENDS ${f} VERBATIM)
  list(APPEND py_copies ${out})
endforeach()
add_custom_target(chargenav_python_files ALL DEPENDS ${py_copies})
add_dependencies(chargenav_python chargenav_python_files)

# Where `cmake --install` puts the package, relative to CMAKE_INSTALL_PREFIX. Debian's
# python3 (sysconfig scheme posix_local) looks in PREFIX/lib/python3.X/dist-packages
# for PREFIX /usr/local (the default prefix), so `cmake --install build` makes
# `/usr/bin/python3 -c "import chargenav"` work; other interpreters: their
# platlib for the prefix.
if(NOT DEFINED CHARGENAV_PYTHON_INSTALL_DIR)
  execute_process(
    COMMAND ${Python3_EXECUTABLE} -c
      "import sysconfig; s = sysconfig.get_default_scheme(); v = '%d.%d' % __import__('sys').version_info[:2]; print(('lib/python' + v + '/dist-packages') if s == 'posix_local' else sysconfig.get_path('platlib', 'posix_prefix', vars={'base': '', 'platbase': ''}).lstrip('/'))"
    OUTPUT_VARIABLE py_dir OUTPUT_STRIP_TRAILING_WHITESPACE RESULT_VARIABLE py_rc)
  if(NOT py_rc EQUAL 0 OR py_dir STREQUAL "")
    set(py_dir lib/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/site-packages)
  endif()
  set(CHARGENAV_PYTHON_INSTALL_DIR ${py_dir} CACHE STRING "Install folder of the Python package, relative to the prefix")
endif()
# The prefix /usr is the distribution's own (the .deb, cmake/packaging.cmake): there
# Debian's policy puts modules for every python3 version in /usr/lib/python3/dist-packages.
# Chosen when the install runs (the same build installs into /usr/local, a scratch
# prefix or the package), so the .deb needs no build of its own.
if(NOT DEFINED CHARGENAV_PYTHON_INSTALL_DIR_USR)
  if(CHARGENAV_PYTHON_INSTALL_DIR MATCHES "^lib/python3[.][0-9]+/dist-packages$")
    set(py_usr_dir lib/python3/dist-packages)
  else()
    set(py_usr_dir ${CHARGENAV_PYTHON_INSTALL_DIR})
  endif()
  set(CHARGENAV_PYTHON_INSTALL_DIR_USR ${py_usr_dir} CACHE STRING
      "Install folder of the Python package, relative to the prefix, when the prefix is /usr")
endif()
install(CODE "
  if(CMAKE_INSTALL_PREFIX STREQUAL \"/usr\")
    set(_chargenav_py_dir \"${CHARGENAV_PYTHON_INSTALL_DIR_USR}\")
  else()
    set(_chargenav_py_dir \"${CHARGENAV_PYTHON_INSTALL_DIR}\")
  endif()" COMPONENT python)
install(TARGETS chargenav_python LIBRARY DESTINATION "\${_chargenav_py_dir}/chargenav" COMPONENT python)
install(FILES ${py_files} DESTINATION "\${_chargenav_py_dir}/chargenav" COMPONENT python)
message(STATUS "chargenav: Python package for ${Python3_EXECUTABLE} (${Python3_VERSION}), installed into PREFIX/${CHARGENAV_PYTHON_INSTALL_DIR} (/usr/${CHARGENAV_PYTHON_INSTALL_DIR_USR} for the prefix /usr)")

if(CHARGENAV_BUILD_TESTS)
  include(${CMAKE_CURRENT_SOURCE_DIR}/python_tests.cmake)
endif()
