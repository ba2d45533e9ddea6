# The chargenav command-line tool. It includes the installed public headers only
# (include/chargenav/...) and links the chargenav:: targets, so this file also builds it
# on its own against an installed copy of the library (the CTest test install.cli,
# tests/package/cli_installed_test.sh; docs/install.md):
#   cmake -S apps -B build-cli -DCMAKE_BUILD_TYPE=Release -DCMAKE_PREFIX_PATH=PREFIX && cmake --build build-cli
if(CMAKE_CURRENT_SOURCE_DIR STREQUAL CMAKE_SOURCE_DIR)
  cmake_minimum_required(VERSION 3.25)
  project(chargenav_cli LANGUAGES CXX)
  if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
    set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
  endif()
  set(CMAKE_CXX_STANDARD 20)
  set(CMAKE_CXX_STANDARD_REQUIRED ON)
  set(CMAKE_CXX_EXTENSIONS OFF)
  set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
  find_package(chargenav REQUIRED)
  # NB: the CLI writes its own JSON output with nlohmann json (a build dependency only).
  find_package(nlohmann_json 3 REQUIRED)
  find_package(Threads REQUIRED)
  set(cli_source_root ${CMAKE_CURRENT_SOURCE_DIR}/..)  # the version script and git describe
  set(cli_version ${chargenav_VERSION})
  set(CHARGENAV_WARNINGS -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion)
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
    list(APPEND CHARGENAV_WARNINGS -Wno-restrict)  # GCC bug 105329 (the root CMakeLists.txt)
  endif()
  include(GNUInstallDirs)
  option(CHARGENAV_INSTALL "Install the CLI (bin/chargenav)" ON)
else()
  set(cli_source_root ${PROJECT_SOURCE_DIR})
  set(cli_version ${PROJECT_VERSION})
endif()

find_package(CLI11 CONFIG REQUIRED)
# The CLI's flag, map and cluster helpers, built once and linked by the CLI, test_cli
# (which parses the declared flags in-process) and fuzz_cli_parse.
set(cli_shared_srcs chargenav/cli_options.cpp chargenav/cli_common.cpp chargenav/cli_map.cpp chargenav/cmd_merge.cpp)
add_library(chargenav_cli_shared STATIC ${cli_shared_srcs})
target_include_directories(chargenav_cli_shared PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/chargenav)
target_compile_options(chargenav_cli_shared PRIVATE ${CHARGENAV_WARNINGS})
# NB: cmd_merge.cpp stamps the version into a shard's identity.
target_compile_definitions(chargenav_cli_shared PRIVATE CHARGENAV_VERSION="${cli_version}")
# NB: not chargenav::internal: the CLI reaches no private header under src/.
target_link_libraries(chargenav_cli_shared PUBLIC chargenav::chargenav nlohmann_json::nlohmann_json CLI11::CLI11 Threads::Threads)
if(CHARGENAV_FUZZ)
  target_compile_options(chargenav_cli_shared PRIVATE -fsanitize=fuzzer-no-link)  # fuzz_cli_parse's coverage
endif()
if(CHARGENAV_CLI_OPTIMIZE)
  target_compile_options(chargenav_cli_shared PRIVATE ${CHARGENAV_CLI_OPTIMIZE})
endif()

file(GLOB app_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/chargenav/*.cpp)
foreach(s IN LISTS cli_shared_srcs)
  list(REMOVE_ITEM app_srcs ${CMAKE_CURRENT_SOURCE_DIR}/${s})
endforeach()
add_executable(chargenav_cli ${app_srcs})
set_target_properties(chargenav_cli PROPERTIES OUTPUT_NAME chargenav
  RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
target_compile_options(chargenav_cli PRIVATE ${CHARGENAV_WARNINGS})
target_link_libraries(chargenav_cli PRIVATE chargenav_cli_shared)
target_compile_definitions(chargenav_cli PRIVATE CHARGENAV_VERSION="${cli_version}")
# NB: the git describe text only in main.cpp (--version), through a header refreshed on
# every build (cmake/version.cmake in script mode) and rewritten only when the text
# changes: a new commit recompiles one file, and --version names the built commit.
set(version_header ${CMAKE_CURRENT_BINARY_DIR}/generated/chargenav_version_text.hpp)
add_custom_target(chargenav_version_text
  COMMAND ${CMAKE_COMMAND} -DPROJECT_SOURCE_DIR=${cli_source_root} -DPROJECT_VERSION=${cli_version}
          -DCHARGENAV_VERSION_HEADER=${version_header} -P ${cli_source_root}/cmake/version.cmake
  BYPRODUCTS ${version_header}
  VERBATIM)
add_dependencies(chargenav_cli chargenav_version_text)
target_include_directories(chargenav_cli PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
if(CHARGENAV_CLI_OPTIMIZE)
  target_compile_options(chargenav_cli PRIVATE ${CHARGENAV_CLI_OPTIMIZE})
endif()
if(CHARGENAV_INSTALL)
  install(TARGETS chargenav_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()
