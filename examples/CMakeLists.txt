# Examples of chargenav as a library, built against an installed copy (docs/embedding.md):
#   cmake --install build --prefix /tmp/chargenav
#   cmake -S examples -B build-examples -DCMAKE_BUILD_TYPE=Release -DCMAKE_PREFIX_PATH=/tmp/chargenav
#   cmake --build build-examples && ctest --test-dir build-examples
# The project's own CTest does exactly this (tests/CMakeLists.txt, examples.*).
cmake_minimum_required(VERSION 3.25)
project(chargenav_examples LANGUAGES CXX)
# Optimised unless told otherwise, as the library itself (docs/embedding.md).
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

find_package(chargenav 0.14 REQUIRED)

# The third-party data (its ros/ folder has the ROS maps): the repository's
# data/third_party next to this folder when there is one (docs/embedding.md).
set(chargenav_repo_data "${CMAKE_CURRENT_SOURCE_DIR}/../data/third_party")
if(NOT IS_DIRECTORY "${chargenav_repo_data}/ros")
  set(chargenav_repo_data "")
endif()
set(CHARGENAV_SHARED_DATA "${chargenav_repo_data}" CACHE PATH
    "The third-party benchmark data (its ros/ folder has the ROS maps; default: ../data/third_party)")

# Plan and smooth on a ROS map (map_server YAML + PGM): search and smooth only.
add_executable(plan_ros_map plan_ros_map.cpp)
target_link_libraries(plan_ros_map PRIVATE chargenav::search chargenav::smooth)

# One DWA cycle for a Mecanum robot next to an obstacle: local only.
add_executable(dwa_step dwa_step.cpp)
target_link_libraries(dwa_step PRIVATE chargenav::local)

# A user's DWA critic (lateral speed) added to the improved set: local only.
add_executable(custom_critic custom_critic.cpp)
target_link_libraries(custom_critic PRIVATE chargenav::local)

# A FusedController driven by a minimal robot loop (no simulator): fusion.
add_executable(fused_loop fused_loop.cpp)
target_link_libraries(fused_loop PRIVATE chargenav::fusion)

# A user's global planner driving a FusedController, against the built-in one: fusion.
add_executable(custom_planner custom_planner.cpp)
target_link_libraries(custom_planner PRIVATE chargenav::fusion)

# docs/embedding.md's snippet fed by a simulated world, on 50 paper_moving seeds beside
# run_episode(): fusion and sim (the world, the scenario file).
add_executable(embedding_loop embedding_loop.cpp)
target_link_libraries(embedding_loop PRIVATE chargenav::sim)
target_compile_definitions(embedding_loop PRIVATE
  CHARGENAV_EXAMPLE_SCENARIO="${CMAKE_CURRENT_SOURCE_DIR}/../data/scenarios/paper_moving.yaml")

enable_testing()
if(CHARGENAV_SHARED_DATA)
  add_test(NAME plan_ros_map COMMAND plan_ros_map ${CHARGENAV_SHARED_DATA}/ros/depot.yaml 2 2 28 13 0.35)
endif()
add_test(NAME dwa_step COMMAND dwa_step)
add_test(NAME custom_critic COMMAND custom_critic)
add_test(NAME fused_loop COMMAND fused_loop)
add_test(NAME custom_planner COMMAND custom_planner)
add_test(NAME embedding_loop COMMAND embedding_loop)
