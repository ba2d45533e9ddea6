# One step of the examples test (tests/CMakeLists.txt, fixtures examples.*), run as
#   cmake -DSTEP=install|configure|build|run|clean -D... -P cmake/examples_test.cmake
# install:   cmake --install BUILD_DIR --prefix PREFIX (a fresh temporary prefix)
# configure: the examples/ project in EXAMPLES_BIN, found through find_package(chargenav)
#            with CMAKE_PREFIX_PATH=PREFIX only
# build:     with PARALLEL jobs (and ccache when LAUNCHER is set)
# run:       its own CTest (every example runs)
# clean:     removes PREFIX and EXAMPLES_BIN
cmake_minimum_required(VERSION 3.25)

function(run)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    string(REPLACE ";" " " cmd "${ARGN}")
    message(FATAL_ERROR "examples test, step ${STEP}: '${cmd}' failed (${rc})")
  endif()
endfunction()

if(STEP STREQUAL "install")
  file(REMOVE_RECURSE "${PREFIX}")
  run(${CMAKE_COMMAND} --install "${BUILD_DIR}" --prefix "${PREFIX}")
elseif(STEP STREQUAL "configure")
  file(REMOVE_RECURSE "${EXAMPLES_BIN}")
  set(args -S "${EXAMPLES_SRC}" -B "${EXAMPLES_BIN}" -G "${GENERATOR}"
      -DCMAKE_BUILD_TYPE=Release
      "-DCMAKE_PREFIX_PATH=${PREFIX}"
      "-DCMAKE_CXX_COMPILER=${CXX_COMPILER}"
      "-DCHARGENAV_SHARED_DATA=${SHARED_DATA}")
  if(LAUNCHER)
    list(APPEND args "-DCMAKE_CXX_COMPILER_LAUNCHER=${LAUNCHER}")
  endif()
  run(${CMAKE_COMMAND} ${args})
elseif(STEP STREQUAL "build")
  run(${CMAKE_COMMAND} --build "${EXAMPLES_BIN}" --parallel ${PARALLEL})
elseif(STEP STREQUAL "run")
  run(${CMAKE_CTEST_COMMAND} --test-dir "${EXAMPLES_BIN}" --output-on-failure)
elseif(STEP STREQUAL "clean")
  file(REMOVE_RECURSE "${PREFIX}" "${EXAMPLES_BIN}")
else()
  message(FATAL_ERROR "examples_test.cmake: unknown STEP '${STEP}'")
endif()
