# The package tests (docs/install.md), label `package`:
#   package.deb  builds the .deb from this build folder (cpack), runs lintian, unpacks it
#                into a temporary root and checks the CLI, the Python module, the
#                versions, and the examples built against the unpacked CMake package;
#   package.pip  `pip install --no-build-isolation` of the source tree into a fresh venv
#                (Debian's python3, --system-site-packages), then tests/python against it.
# Both fail, not skip, when a tool is missing (scripts/setup.sh installs lintian,
# help2man, python3-pip, python3-venv). Not under the sanitizers (no Python module there,
# and the installed static libraries would need the sanitizer runtime).
if(CHARGENAV_SANITIZE OR CHARGENAV_FUZZ)
  return()
endif()
find_program(CHARGENAV_CCACHE ccache)
set(launcher "")
if(CHARGENAV_CCACHE)
  set(launcher ${CHARGENAV_CCACHE})
endif()

if(CHARGENAV_INSTALL AND CHARGENAV_PYTHON AND PROJECT_IS_TOP_LEVEL)  # cmake/packaging.cmake included
  add_test(NAME package.deb
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/deb_test.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR}
                   ${PROJECT_BINARY_DIR}/package-test ${Python3_EXECUTABLE} ${CMAKE_GENERATOR}
                   ${CMAKE_CXX_COMPILER} "${CHARGENAV_SHARED_DATA}" "${launcher}")
  # NB: COST: started first under ctest -j (a clean clone has no timing history), so
  # that they overlap the rest of the suite instead of ending it.
  set_tests_properties(package.deb PROPERTIES LABELS "package;slow" TIMEOUT 600 COST 500)
endif()

if(CHARGENAV_PYTHON)
  add_test(NAME package.pip
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/pip_test.sh ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR}/pip-test
                   ${Python3_EXECUTABLE} $<TARGET_FILE:chargenav_cli> "${CHARGENAV_SHARED_DATA}" ${PROJECT_VERSION})
  set_tests_properties(package.pip PROPERTIES LABELS "package;slow;python" TIMEOUT 900 COST 1000)
endif()

# The version text without a git checkout (a tarball, the .deb's build from an unpacked
# source): cmake/version.cmake on a source folder with no .git gives the number alone.
add_test(NAME package.version_without_git
         COMMAND ${CMAKE_COMMAND} -DPROJECT_SOURCE_DIR=${CMAKE_CURRENT_BINARY_DIR}/no-such-checkout
                 -DPROJECT_VERSION=${PROJECT_VERSION} -P ${PROJECT_SOURCE_DIR}/cmake/version.cmake)
string(REPLACE "." "[.]" version_re "${PROJECT_VERSION}")
set_tests_properties(package.version_without_git PROPERTIES LABELS package
  PASS_REGULAR_EXPRESSION "-- chargenav ${version_re}\n" FAIL_REGULAR_EXPRESSION "[(]git")
