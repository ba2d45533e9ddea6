# The ROS 1 adapter (docs/ros.md): chargenav_ros1_node (the navigation node, over the
# middleware-free bridge module) and chargenav_ros1_sim (a robot in chargenav's simulated
# world). Found through pkg-config, without catkin (Debian's ROS 1 packages); built when
# CHARGENAV_BUILD_ROS1 is on (the top-level CMakeLists.txt). Not installed: the Debian
# package of chargenav does not depend on ROS.
#
# NB: ROS 1's generated message headers are not C++20 (std::allocator<void>::rebind), so
# the files that include them are C++17 and reach chargenav only through src/core_api.hpp,
# whose two implementation files (node_core.cpp, sim_core.cpp) are C++20 libraries.
add_library(chargenav_ros1_core STATIC src/node_core.cpp)
target_link_libraries(chargenav_ros1_core PUBLIC chargenav::bridge)
target_compile_options(chargenav_ros1_core PRIVATE ${CHARGENAV_WARNINGS})
add_library(chargenav_ros1_simcore STATIC src/sim_core.cpp)
target_link_libraries(chargenav_ros1_simcore PUBLIC chargenav::bridge chargenav::sim)
target_compile_options(chargenav_ros1_simcore PRIVATE ${CHARGENAV_WARNINGS})

add_library(chargenav_ros1_convert STATIC src/ros_convert.cpp)
set_target_properties(chargenav_ros1_convert PROPERTIES CXX_STANDARD 17)
target_link_libraries(chargenav_ros1_convert PUBLIC PkgConfig::CHARGENAV_ROS1)

add_executable(chargenav_ros1_node src/chargenav_ros1_node.cpp)
# NB: $<LINK_ONLY:>: the C++20 libraries are linked without their usage requirements
# (cxx_std_20 would make these files C++20 again).
target_link_libraries(chargenav_ros1_node PRIVATE chargenav_ros1_convert $<LINK_ONLY:chargenav_ros1_core>)
add_executable(chargenav_ros1_sim src/chargenav_ros1_sim.cpp)
target_link_libraries(chargenav_ros1_sim PRIVATE chargenav_ros1_convert $<LINK_ONLY:chargenav_ros1_simcore>
                      $<LINK_ONLY:chargenav_ros1_core>)
foreach(t chargenav_ros1_node chargenav_ros1_sim chargenav_ros1_convert)
  set_target_properties(${t} PROPERTIES CXX_STANDARD 17 CXX_STANDARD_REQUIRED ON)
  target_compile_options(${t} PRIVATE -Wall -Wextra)
endforeach()

# roslaunch finds nodes by package: this folder, with the two executables, is the package.
configure_file(package.xml.in ${CMAKE_CURRENT_BINARY_DIR}/package.xml @ONLY)
