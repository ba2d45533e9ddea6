cmake_minimum_required(VERSION 3.25)
# The version, declared here only (docs/versions.md): the CLI's --version, the Python
# package's __version__, chargenavConfigVersion.cmake, the .deb and setup.py read it.
project(chargenav VERSION 0.14.0 LANGUAGES CXX)
include(cmake/version.cmake)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

# The tests, the benchmarks and the CLI are built by default only when chargenav is
# the top-level project (not when another project adds it with add_subdirectory or
# FetchContent); each dependency is looked for only by what uses it (docs/embedding.md).
option(CHARGENAV_BUILD_TESTS "Build the GoogleTest suite (needs the CLI)" ${PROJECT_IS_TOP_LEVEL})
option(CHARGENAV_BUILD_BENCH "Build the Google Benchmark programs" ${PROJECT_IS_TOP_LEVEL})
option(CHARGENAV_BUILD_CLI "Build the chargenav command-line tool" ${PROJECT_IS_TOP_LEVEL})
option(CHARGENAV_INSTALL "Generate the install rules and the chargenav package config" ON)
option(CHARGENAV_FUZZ "Build the libFuzzer targets in fuzz/ (clang only; docs/reliability.md)" OFF)
# Sanitizers for every target, e.g. -DCHARGENAV_SANITIZE=address,undefined
# (docs/reliability.md). Any report aborts the program: a test that trips one fails.
set(CHARGENAV_SANITIZE "" CACHE STRING "Comma-separated -fsanitize= list for every target (empty: none)")
if(CHARGENAV_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "CHARGENAV_FUZZ needs clang (libFuzzer): -DCMAKE_CXX_COMPILER=clang++")
  endif()
  if(NOT CHARGENAV_SANITIZE)
    set(CHARGENAV_SANITIZE address,undefined)
  endif()
  # NB: libFuzzer's coverage instrumentation goes on the libraries (chargenav_module)
  # and the fuzz targets only: the tests and the CLI built in the same folder do not
  # need it, and it made their instrumented build about 15 % slower.
endif()
if(CHARGENAV_SANITIZE)
  add_compile_options(-fsanitize=${CHARGENAV_SANITIZE} -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=${CHARGENAV_SANITIZE} -fno-sanitize-recover=all)
endif()

# Test code, not the libraries it tests, is compiled at this optimisation level: the
# libraries keep the build type's flags (-O3 in Release), while the test bodies (mostly
# GoogleTest macros) build about twice as fast at -O1 and run no hot loop of their own.
# scripts/sanitize.sh passes -O0 (the instrumented test bodies build 2.5x faster).
# Empty: the build type's flags for the tests too.
set(CHARGENAV_TEST_OPTIMIZE "-O1" CACHE STRING "Optimisation flag for the test executables' own code (empty: the build type's)")
# The same for the CLI's own code (apps/: parsing flags, writing reports; the work is in
# the libraries). Empty by default: the installed tool is built with the build type's
# flags; scripts/sanitize.sh passes -O0, which halves the instrumented CLI's compile.
set(CHARGENAV_CLI_OPTIMIZE "" CACHE STRING "Optimisation flag for the CLI's own code (empty: the build type's)")

# The third-party benchmark data (movingai/, ros/, barn/) the tests, the benchmarks, the
# fuzz targets and the Python tests read: the repository's own copy by default
# (data/third_party/README.md), so a clone needs nothing beside it. Another folder with
# the same layout can be given with -DCHARGENAV_SHARED_DATA=DIR. A cache still holding
# the old default (../shared/data beside the clone) is moved to the new one.
set(CHARGENAV_SHARED_DATA "${PROJECT_SOURCE_DIR}/data/third_party" CACHE PATH
    "Third-party benchmark data (movingai/, ros/, barn/); default: data/third_party")
if(CHARGENAV_SHARED_DATA STREQUAL "${PROJECT_SOURCE_DIR}/../shared/data")
  set_property(CACHE CHARGENAV_SHARED_DATA PROPERTY VALUE "${PROJECT_SOURCE_DIR}/data/third_party")
  set(CHARGENAV_SHARED_DATA "${PROJECT_SOURCE_DIR}/data/third_party")
endif()

if(CHARGENAV_BUILD_TESTS AND NOT CHARGENAV_BUILD_CLI)
  message(FATAL_ERROR "CHARGENAV_BUILD_TESTS=ON needs CHARGENAV_BUILD_CLI=ON (the CLI tests run the binary)")
endif()

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

# What the libraries need (cmake/chargenavConfig.cmake.in looks for the same for an
# installed copy). nlohmann json is only a build dependency: no public header
# includes it (it is linked as $<BUILD_INTERFACE:...>, header-only).
find_package(PkgConfig REQUIRED)
pkg_check_modules(FFTW3 REQUIRED IMPORTED_TARGET fftw3)
pkg_check_modules(FFTW3F REQUIRED IMPORTED_TARGET fftw3f)
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(Threads REQUIRED)
# Eigen is header-only and used by the sources of perception/ only (the tracker's
# Kalman filter): no public header includes it.
find_package(Eigen3 3.3 REQUIRED NO_MODULE)

set(CHARGENAV_WARNINGS -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion)
# NB: GCC 12 warns -Wrestrict on std::string concatenations at -O3, a known false
# positive inside libstdc++ (GCC bug 105329); it is the only warning of the Release build.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  list(APPEND CHARGENAV_WARNINGS -Wno-restrict)
endif()

# One static library per module (see docs/architecture.md); the dependency
# graph below is the architecture: nothing points back up.
#   core <- grid <- search, metrics <- smooth ; search, smooth, metrics <- pipeline (plan -> smooth -> measure)
#   core <- robot <- local (also grid)  <- fusion (also perception, search, smooth, metrics, pipeline) <- sim
#   grid <- perception (scans, ray casting, clustering, tracking; knows no local, fusion or sim)
#   fusion <- bridge (a robot adapter's middleware-free half: messages, goals, the Navigator; no sim)
#   render (grid) ; experiments (search, smooth, metrics, sim, render)
# Each is installed and exported as chargenav::<module>; PRIVATE_BUILD lists
# header-only dependencies of its sources only (not exported).
set(CHARGENAV_MODULES "")
function(chargenav_module name)
  cmake_parse_arguments(M "" "" "DEPS;EXTERNAL;PRIVATE_BUILD" ${ARGN})
  file(GLOB_RECURSE srcs CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/${name}/*.cpp)
  if(srcs)
    add_library(chargenav_${name} STATIC ${srcs})
    target_include_directories(chargenav_${name} PUBLIC
      $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
      $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
    # NB: the modules' private headers under src/ (e.g. "core/segment_clip.hpp") are
    # reachable from every module's sources; they are not installed.
    target_include_directories(chargenav_${name} PRIVATE ${PROJECT_SOURCE_DIR}/src)
    target_compile_options(chargenav_${name} PRIVATE ${CHARGENAV_WARNINGS})
    if(CHARGENAV_FUZZ)
      target_compile_options(chargenav_${name} PRIVATE -fsanitize=fuzzer-no-link)
    endif()
    set(vis PUBLIC)
  else()
    add_library(chargenav_${name} INTERFACE)
    target_include_directories(chargenav_${name} INTERFACE
      $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
      $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
    set(vis INTERFACE)
  endif()
  target_compile_features(chargenav_${name} ${vis} cxx_std_20)
  foreach(d IN LISTS M_DEPS)
    target_link_libraries(chargenav_${name} ${vis} chargenav_${d})
  endforeach()
  if(M_EXTERNAL)
    target_link_libraries(chargenav_${name} ${vis} ${M_EXTERNAL})
  endif()
  foreach(d IN LISTS M_PRIVATE_BUILD)
    target_link_libraries(chargenav_${name} PRIVATE $<BUILD_INTERFACE:${d}>)
  endforeach()
  set_target_properties(chargenav_${name} PROPERTIES EXPORT_NAME ${name})
  add_library(chargenav::${name} ALIAS chargenav_${name})
  set(CHARGENAV_MODULES ${CHARGENAV_MODULES} chargenav_${name} PARENT_SCOPE)
endfunction()

chargenav_module(core)
chargenav_module(grid    DEPS core EXTERNAL PkgConfig::FFTW3 PkgConfig::FFTW3F yaml-cpp)
chargenav_module(search  DEPS grid EXTERNAL Threads::Threads)
chargenav_module(metrics DEPS grid)
chargenav_module(smooth  DEPS grid metrics)
chargenav_module(pipeline DEPS search smooth metrics EXTERNAL Threads::Threads)
chargenav_module(robot   DEPS core)
chargenav_module(local   DEPS robot grid)
chargenav_module(perception DEPS grid PRIVATE_BUILD Eigen3::Eigen)
chargenav_module(fusion  DEPS local perception search smooth metrics pipeline)
# The middleware-free half of a robot adapter (ROS 1 node: ros1/, docs/ros.md).
chargenav_module(bridge  DEPS fusion grid robot perception)
chargenav_module(sim     DEPS fusion local perception search smooth metrics pipeline EXTERNAL yaml-cpp PRIVATE_BUILD nlohmann_json::nlohmann_json)
chargenav_module(render  DEPS grid EXTERNAL PkgConfig::CAIRO PRIVATE_BUILD nlohmann_json::nlohmann_json)
chargenav_module(experiments DEPS search smooth metrics pipeline sim render EXTERNAL Threads::Threads
                 PRIVATE_BUILD nlohmann_json::nlohmann_json)

add_library(chargenav INTERFACE)
target_link_libraries(chargenav INTERFACE ${CHARGENAV_MODULES})
add_library(chargenav::chargenav ALIAS chargenav)

# The project's own targets (CLI, tests, benchmarks, fuzz targets) also reach the
# private headers under src/ (e.g. "sim/sim_json.hpp": the JSON of traces and
# scenarios) and nlohmann json. Not installed.
add_library(chargenav_internal INTERFACE)
target_include_directories(chargenav_internal INTERFACE ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(chargenav_internal INTERFACE nlohmann_json::nlohmann_json)
add_library(chargenav::internal ALIAS chargenav_internal)

if(CHARGENAV_INSTALL)
  install(TARGETS ${CHARGENAV_MODULES} chargenav EXPORT chargenavTargets
          ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
          LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
          INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/include/chargenav DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  set(CHARGENAV_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/chargenav)
  install(EXPORT chargenavTargets NAMESPACE chargenav:: DESTINATION ${CHARGENAV_CMAKE_DIR})
  configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/chargenavConfig.cmake.in
    ${PROJECT_BINARY_DIR}/chargenavConfig.cmake INSTALL_DESTINATION ${CHARGENAV_CMAKE_DIR})
  write_basic_package_version_file(${PROJECT_BINARY_DIR}/chargenavConfigVersion.cmake
    COMPATIBILITY SameMinorVersion)
  install(FILES ${PROJECT_BINARY_DIR}/chargenavConfig.cmake ${PROJECT_BINARY_DIR}/chargenavConfigVersion.cmake
          DESTINATION ${CHARGENAV_CMAKE_DIR})
endif()

if(CHARGENAV_BUILD_CLI)
  add_subdirectory(apps)
endif()

# The ROS 1 nodes (ros1/, docs/ros.md): on by default when Debian's ROS 1 packages are
# found through pkg-config (scripts/setup.sh installs them), and chargenav is the
# top-level project, without sanitizers or fuzzing (their runtimes are not in ROS's libraries).
set(CHARGENAV_ROS1_MODULES roscpp actionlib rosconsole roscpp_serialization rostime tf2_ros std_msgs nav_msgs
    sensor_msgs geometry_msgs move_base_msgs visualization_msgs rosgraph_msgs tf2_msgs actionlib_msgs)
set(chargenav_ros1_default OFF)
if(PROJECT_IS_TOP_LEVEL AND NOT CHARGENAV_SANITIZE AND NOT CHARGENAV_FUZZ)
  pkg_check_modules(CHARGENAV_ROS1 QUIET IMPORTED_TARGET ${CHARGENAV_ROS1_MODULES})
  set(chargenav_ros1_default ${CHARGENAV_ROS1_FOUND})
endif()
option(CHARGENAV_BUILD_ROS1 "Build the ROS 1 navigation and simulator nodes (ros1/, docs/ros.md)" ${chargenav_ros1_default})
if(CHARGENAV_BUILD_ROS1)
  if(NOT TARGET PkgConfig::CHARGENAV_ROS1)
    pkg_check_modules(CHARGENAV_ROS1 REQUIRED IMPORTED_TARGET ${CHARGENAV_ROS1_MODULES})
  endif()
  add_subdirectory(ros1)
endif()

if(CHARGENAV_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(CHARGENAV_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(CHARGENAV_FUZZ)
  add_subdirectory(fuzz)
endif()

# The Python package `chargenav` (python/, docs/python.md): on when pybind11 and
# Python 3's headers are found, never under the sanitizers (python/find_python.cmake).
include(python/find_python.cmake)
option(CHARGENAV_PYTHON "Build the Python package (pybind11-dev, python3-dev)" ${CHARGENAV_PYTHON_FOUND})
if(CHARGENAV_PYTHON)
  add_subdirectory(python)
endif()

# The Debian package (cpack -G DEB; scripts/package.sh, docs/install.md), after apps/
# and python/ so that it sees the CLI and the Python module. Never from a sanitizer
# or fuzz build (help2man would run the instrumented CLI; such a build is not shipped).
if(CHARGENAV_INSTALL AND PROJECT_IS_TOP_LEVEL AND NOT CHARGENAV_SANITIZE AND NOT CHARGENAV_FUZZ)
  include(cmake/packaging.cmake)
endif()
# Its tests and pip's (tests/package: label package), after python/ (the interpreter).
if(CHARGENAV_BUILD_TESTS)
  add_subdirectory(tests/package)
endif()
