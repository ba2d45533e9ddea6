cmake_minimum_required(VERSION 3.25)
project(chargenav VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(CHARGENAV_BUILD_TESTS "Build the GoogleTest suite" ON)
option(CHARGENAV_BUILD_BENCH "Build the Google Benchmark programs" ON)

find_package(PkgConfig REQUIRED)
pkg_check_modules(FFTW3 REQUIRED IMPORTED_TARGET fftw3)
pkg_check_modules(FFTW3F REQUIRED IMPORTED_TARGET fftw3f)
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 CONFIG REQUIRED)
find_package(Threads REQUIRED)

set(CHARGENAV_WARNINGS -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion)

# One static library per module (see docs/architecture.md); the dependency
# graph below is the architecture: nothing points back up.
#   core <- grid <- search, metrics <- smooth
#   core <- robot <- local (also grid)  <- sim (also search, smooth, metrics)
#   render (grid, metrics, sim)
function(chargenav_module name)
  cmake_parse_arguments(M "" "" "DEPS;EXTERNAL" ${ARGN})
  file(GLOB_RECURSE srcs CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/${name}/*.cpp)
  if(srcs)
    add_library(chargenav_${name} STATIC ${srcs})
    target_include_directories(chargenav_${name} PUBLIC
      $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>)
    target_compile_options(chargenav_${name} PRIVATE ${CHARGENAV_WARNINGS})
    set(vis PUBLIC)
  else()
    add_library(chargenav_${name} INTERFACE)
    target_include_directories(chargenav_${name} INTERFACE
      $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>)
    set(vis INTERFACE)
  endif()
  foreach(d IN LISTS M_DEPS)
    target_link_libraries(chargenav_${name} ${vis} chargenav_${d})
  endforeach()
  if(M_EXTERNAL)
    target_link_libraries(chargenav_${name} ${vis} ${M_EXTERNAL})
  endif()
  add_library(chargenav::${name} ALIAS chargenav_${name})
endfunction()

chargenav_module(core)
chargenav_module(grid    DEPS core EXTERNAL PkgConfig::FFTW3 PkgConfig::FFTW3F yaml-cpp)
chargenav_module(search  DEPS grid)
chargenav_module(metrics DEPS grid)
chargenav_module(smooth  DEPS grid metrics)
chargenav_module(robot   DEPS core)
chargenav_module(local   DEPS robot grid)
chargenav_module(sim     DEPS local search smooth metrics EXTERNAL yaml-cpp nlohmann_json::nlohmann_json)
chargenav_module(render  DEPS grid metrics sim EXTERNAL PkgConfig::CAIRO nlohmann_json::nlohmann_json)
chargenav_module(experiments DEPS search smooth metrics sim render)

add_library(chargenav INTERFACE)
target_link_libraries(chargenav INTERFACE
  chargenav_core chargenav_grid chargenav_search chargenav_metrics chargenav_smooth
  chargenav_robot chargenav_local chargenav_sim chargenav_render chargenav_experiments)
add_library(chargenav::chargenav ALIAS chargenav)

add_subdirectory(apps)

if(CHARGENAV_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(CHARGENAV_BUILD_BENCH)
  add_subdirectory(bench)
endif()
