# The Debian package (docs/install.md): `cpack -G DEB` in a Release build folder
# (scripts/package.sh) makes chargenav_<version>_<arch>.deb with the CLI, the static
# libraries, the headers, the CMake package config, the Python module (in
# /usr/lib/python3/dist-packages, for Debian's python3), a man page made by help2man
# from `chargenav --help`, the copyright file and the changelog. Installed under /usr
# whatever CMAKE_INSTALL_PREFIX the build has (the CMake package is relocatable, the
# Python folder is chosen at install time: python/CMakeLists.txt), so the build the
# tests use packages as it is. Included by the root CMakeLists.txt after apps/ and python/.

set(CHARGENAV_DOC_DIR ${CMAKE_INSTALL_DATADIR}/doc/chargenav)

# The man page: help2man runs the built CLI (--help, --version) after each link.
# Without help2man (scripts/setup.sh installs it) no man page is made or installed.
if(CHARGENAV_BUILD_CLI)
  find_program(CHARGENAV_HELP2MAN help2man)
  find_program(CHARGENAV_GZIP gzip)
  if(CHARGENAV_HELP2MAN AND CHARGENAV_GZIP)
    set(man ${PROJECT_BINARY_DIR}/man/chargenav.1)
    add_custom_command(OUTPUT ${man}.gz
      COMMAND ${CMAKE_COMMAND} -E make_directory ${PROJECT_BINARY_DIR}/man
      COMMAND ${CHARGENAV_HELP2MAN} --no-info --no-discard-stderr
              --name "path planning and driving for a Mecanum-wheel charging robot"
              --output ${man} $<TARGET_FILE:chargenav_cli>
      # NB: -n: no name or time stamp in the gzip header (lintian: package-contains-timestamped-gzip)
      COMMAND ${CHARGENAV_GZIP} -9nf ${man}
      DEPENDS chargenav_cli
      COMMENT "help2man: the chargenav(1) man page"
      VERBATIM)
    add_custom_target(chargenav_man ALL DEPENDS ${man}.gz)
    install(FILES ${man}.gz DESTINATION ${CMAKE_INSTALL_MANDIR}/man1)
  else()
    message(STATUS "chargenav: no man page (help2man not found: apt-get install help2man)")
  endif()
endif()

# /usr/share/doc/chargenav: copyright (Debian's machine-readable format) and the Debian
# changelog, made from CHANGELOG.md: one entry per release. A version without a Debian
# revision makes a native package, whose changelog is changelog.gz.
set(CHARGENAV_DEB_MAINTAINER "chargenav maintainers <maintainers@users.noreply.chargenav.example>"
    CACHE STRING "The Maintainer field of the .deb and the Debian changelog's signature")
set(deb_changelog ${PROJECT_BINARY_DIR}/debian/changelog)
file(STRINGS ${PROJECT_SOURCE_DIR}/CHANGELOG.md changelog_lines ENCODING UTF-8)
set(deb_text "")
set(entry "")
set(entry_date "")
# Headings "## 0.12.0 (2026-12-24): title", then "- " items (folded lines are joined).
# NB: two releases on one day (0.12.0 and 0.13.0) must still have increasing dates
# (lintian: latest-changelog-entry-without-new-date): the time of day is the release's
# minor version in minutes (0.13.0 on 2026-12-24 is 00:13), so they sort by version.
macro(chargenav_flush_entry)
  if(entry)
    math(EXPR entry_hour "${entry_minor} / 60 % 24")
    math(EXPR entry_minute "${entry_minor} % 60")
    execute_process(COMMAND date -u -R -d "${entry_date} ${entry_hour}:${entry_minute}:00"
                    OUTPUT_VARIABLE rfc_date OUTPUT_STRIP_TRAILING_WHITESPACE RESULT_VARIABLE date_rc)
    if(NOT date_rc EQUAL 0)
      message(FATAL_ERROR "CHANGELOG.md: the release date '${entry_date}' is not a date (YYYY-MM-DD)")
    endif()
    string(APPEND deb_text "${entry}\n -- ${CHARGENAV_DEB_MAINTAINER}  ${rfc_date}\n\n")
  endif()
endmacro()
set(in_item OFF)
foreach(line IN LISTS changelog_lines)
  if(line MATCHES "^## ([0-9]+[.][0-9]+[.][0-9]+) [(]([0-9-]+)[)]")
    chargenav_flush_entry()
    set(entry_version ${CMAKE_MATCH_1})
    set(entry_date ${CMAKE_MATCH_2})
    set(entry "chargenav (${entry_version}) unstable; urgency=medium\n\n")
    string(REGEX REPLACE "^[0-9]+[.]([0-9]+)[.].*" "\\1" entry_minor "${entry_version}")
    set(in_item OFF)
    if(NOT DEFINED first_version)
      set(first_version ${entry_version})
    endif()
  elseif(entry AND line MATCHES "^- (.*)")
    string(APPEND entry "  * ${CMAKE_MATCH_1}\n")
    set(in_item ON)
  elseif(entry AND in_item AND line MATCHES "^  +(.*)")
    string(APPEND entry "    ${CMAKE_MATCH_1}\n")
  else()
    set(in_item OFF)
  endif()
endforeach()
chargenav_flush_entry()
if(NOT first_version STREQUAL PROJECT_VERSION)
  message(FATAL_ERROR "CHANGELOG.md: the newest release is '${first_version}', the project's version "
                      "(project() in CMakeLists.txt) is ${PROJECT_VERSION}: add a section '## ${PROJECT_VERSION} (YYYY-MM-DD): ...'")
endif()
file(WRITE ${deb_changelog} "${deb_text}")
add_custom_command(OUTPUT ${deb_changelog}.gz
  COMMAND ${CMAKE_COMMAND} -E copy ${deb_changelog} ${deb_changelog}.tmp
  COMMAND gzip -9nf ${deb_changelog}.tmp
  COMMAND ${CMAKE_COMMAND} -E rename ${deb_changelog}.tmp.gz ${deb_changelog}.gz
  DEPENDS ${deb_changelog} VERBATIM)
add_custom_target(chargenav_deb_changelog ALL DEPENDS ${deb_changelog}.gz)
install(FILES ${deb_changelog}.gz DESTINATION ${CHARGENAV_DOC_DIR} RENAME changelog.gz)
install(FILES ${PROJECT_SOURCE_DIR}/cmake/copyright DESTINATION ${CHARGENAV_DOC_DIR})

set(CPACK_PACKAGE_NAME chargenav)
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGE_VENDOR "chargenav")
set(CPACK_PACKAGE_CONTACT "${CHARGENAV_DEB_MAINTAINER}")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "path planning and driving for a Mecanum-wheel charging robot")
set(CPACK_PACKAGE_DESCRIPTION
"chargenav implements the hybrid planner of Zhu & Chen (Electronics 14(12)
2318, 2025) for a mobile charging robot with four Mecanum wheels: an
improved A* beside the traditional A*, Dijkstra and Jump Point Search,
segmented dynamic-order Bezier smoothing with a curvature limit, an improved
Dynamic Window Approach and their fusion in a closed-loop simulator with
unknown and moving obstacles. It reads ROS map_server, MovingAI and BARN
maps.
.
This package holds the chargenav command-line tool, the C++20 static
libraries with their headers and CMake package (find_package(chargenav)),
and the Python 3 module chargenav.")
set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
# NB: DESTDIR staging, so the install scripts see CMAKE_INSTALL_PREFIX=/usr (the
# Python folder is chosen from it: python/CMakeLists.txt).
set(CPACK_SET_DESTDIR ON)
set(CPACK_INSTALL_PREFIX /usr)
set(CPACK_STRIP_FILES ON)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_MAINTAINER "${CHARGENAV_DEB_MAINTAINER}")
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_PACKAGE_PRIORITY optional)
# The CLI's and the Python module's shared libraries, from dpkg-shlibdeps.
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(deb_depends "")
if(CHARGENAV_PYTHON)
  # The module is built for one Python (its ABI tag: cpython-311) and hands out numpy arrays.
  math(EXPR py_next "${Python3_VERSION_MINOR} + 1")
  set(deb_depends "python3 (>= ${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}), python3 (<< ${Python3_VERSION_MAJOR}.${py_next}), python3-numpy")
endif()
set(CPACK_DEBIAN_PACKAGE_DEPENDS "${deb_depends}")
# What find_package(chargenav) and a build against the static libraries need
# (cmake/chargenavConfig.cmake.in): recommended, not required by the CLI or Python.
set(CPACK_DEBIAN_PACKAGE_RECOMMENDS "cmake, g++, pkg-config, libyaml-cpp-dev, libfftw3-dev, libcairo2-dev")
set(CPACK_DEBIAN_PACKAGE_CONTROL_STRICT_PERMISSION ON)
set(CPACK_DEBIAN_COMPRESSION_TYPE xz)
include(CPack)
