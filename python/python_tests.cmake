# The Python package's tests, examples and install check in CTest (label `python`;
# docs/python.md, "Tests"). Run with the interpreter the package is built for (Debian's
# python3, which has python3-pytest, -numpy and -matplotlib), the package taken from the
# build tree (PYTHONPATH), the CLI as the reference for the C++ library's results.
set(py_env
  PYTHONPATH=${CHARGENAV_PYTHON_BUILD_DIR}
  PYTHONDONTWRITEBYTECODE=1
  MPLBACKEND=Agg
  CHARGENAV_CLI=$<TARGET_FILE:chargenav_cli>
  CHARGENAV_SOURCE_DIR=${PROJECT_SOURCE_DIR}
  CHARGENAV_SHARED_DATA=${CHARGENAV_SHARED_DATA})
file(GLOB py_tests CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/tests/python/test_*.py)
foreach(t IN LISTS py_tests)
  get_filename_component(name ${t} NAME_WE)
  add_test(NAME python.${name}
           COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${t}
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}/tests/python)
  set_tests_properties(python.${name} PROPERTIES LABELS python ENVIRONMENT "${py_env}")
endforeach()

# The examples (examples/python/), writing into the build tree.
set(py_out ${PROJECT_BINARY_DIR}/python-examples)
add_test(NAME python.example.plan_ros_map
         COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/examples/python/plan_ros_map.py
                 ${CHARGENAV_SHARED_DATA}/ros/depot.yaml --out ${py_out}/plan_ros_map.png)
add_test(NAME python.example.sweep
         COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/examples/python/sweep.py --quick --out ${py_out}/sweep.png)
set_tests_properties(python.example.plan_ros_map python.example.sweep PROPERTIES LABELS python ENVIRONMENT "${py_env}")

# `cmake --install --component python` into a scratch prefix, then the package imported
# from there alone (no build tree on the path), from another folder.
set(py_prefix ${PROJECT_BINARY_DIR}/python-install-test)
add_test(NAME python.install
         COMMAND ${CMAKE_COMMAND} -E env --unset=PYTHONPATH
                 sh -c "rm -rf '${py_prefix}' && '${CMAKE_COMMAND}' --install '${PROJECT_BINARY_DIR}' --prefix '${py_prefix}' --component python >/dev/null && cd / && PYTHONPATH='${py_prefix}/${CHARGENAV_PYTHON_INSTALL_DIR}' '${Python3_EXECUTABLE}' -c \"import chargenav, sys; assert chargenav.__file__.startswith('${py_prefix}/'), chargenav.__file__; m = chargenav.load_map('${PROJECT_SOURCE_DIR}/data/maps/paper_10x10.txt'); print(chargenav.plan(m))\" && rm -rf '${py_prefix}'")
set_tests_properties(python.install PROPERTIES LABELS python)
