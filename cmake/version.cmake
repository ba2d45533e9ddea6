# The version of this build (docs/versions.md). The number is declared once, in the root
# CMakeLists.txt's project(chargenav VERSION ...); everything else (the CLI's --version,
# chargenav.__version__, chargenavConfigVersion.cmake, the .deb's Version, setup.py)
# takes it from there.
#
# CHARGENAV_GIT_DESCRIBE: `git describe --always --dirty` of the source tree, read at
# configure time and again on every build (apps/CMakeLists.txt runs this file as a
# script with CHARGENAV_VERSION_HEADER set, so that --version names the commit the CLI
# was built from, not the one cmake last ran at), or empty when the sources are not a
# git checkout (a tarball, an unpacked source package) or git is not installed: the
# version number alone is then printed. It only labels the build; nothing depends on it.
set(CHARGENAV_GIT_DESCRIBE "")
if(EXISTS "${PROJECT_SOURCE_DIR}/.git")   # a folder, or a file in a git worktree
  find_package(Git QUIET)
  if(GIT_FOUND)
    execute_process(COMMAND "${GIT_EXECUTABLE}" describe --always --dirty
                    WORKING_DIRECTORY "${PROJECT_SOURCE_DIR}"
                    OUTPUT_VARIABLE _chargenav_describe ERROR_QUIET
                    RESULT_VARIABLE _chargenav_describe_rc
                    OUTPUT_STRIP_TRAILING_WHITESPACE)
    if(_chargenav_describe_rc EQUAL 0)
      set(CHARGENAV_GIT_DESCRIBE "${_chargenav_describe}")
    endif()
    unset(_chargenav_describe)
    unset(_chargenav_describe_rc)
  endif()
endif()
# What `chargenav --version` prints after "chargenav ": "0.12.0 (git 1a2b3c4-dirty)".
if(CHARGENAV_GIT_DESCRIBE)
  set(CHARGENAV_VERSION_TEXT "${PROJECT_VERSION} (git ${CHARGENAV_GIT_DESCRIBE})")
else()
  set(CHARGENAV_VERSION_TEXT "${PROJECT_VERSION}")
endif()
message(STATUS "chargenav ${CHARGENAV_VERSION_TEXT}")
# Script mode with CHARGENAV_VERSION_HEADER: write the text as a header, touching it only
# when the text changed (so a build with no new commit recompiles nothing).
if(CHARGENAV_VERSION_HEADER)
  set(_chargenav_header "#pragma once\n#define CHARGENAV_VERSION_TEXT \"${CHARGENAV_VERSION_TEXT}\"\n")
  set(_chargenav_old "")
  if(EXISTS "${CHARGENAV_VERSION_HEADER}")
    file(READ "${CHARGENAV_VERSION_HEADER}" _chargenav_old)
  endif()
  if(NOT _chargenav_old STREQUAL _chargenav_header)
    file(WRITE "${CHARGENAV_VERSION_HEADER}" "${_chargenav_header}")
  endif()
  unset(_chargenav_header)
  unset(_chargenav_old)
endif()
