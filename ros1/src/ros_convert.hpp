#pragma once
/// Copies between ROS 1 messages and the plain structs of core_api.hpp, field by field
/// (C++17: see core_api.hpp). No rule of its own: the rules, and their tests, are in the
/// bridge module (bridge/messages.hpp).
#include <geometry_msgs/Pose.h>
#include <geometry_msgs/Transform.h>
#include <geometry_msgs/Twist.h>
#include <nav_msgs/OccupancyGrid.h>
#include <nav_msgs/Odometry.h>
#include <nav_msgs/Path.h>
#include <sensor_msgs/LaserScan.h>

#include <string>
#include <utility>
#include <vector>

#include "core_api.hpp"

namespace chargenav::ros1 {

GridData from_ros(const nav_msgs::OccupancyGrid& m);
nav_msgs::OccupancyGrid to_ros(const GridData& m, const std::string& frame, const ros::Time& stamp);
ScanData from_ros(const sensor_msgs::LaserScan& m);
sensor_msgs::LaserScan to_ros(const ScanData& s, const std::string& frame, const ros::Time& stamp);
/// The body twist of an Odometry message (ROS: the twist is in child_frame_id).
Vel twist_from_ros(const nav_msgs::Odometry& m);
nav_msgs::Odometry odometry_to_ros(const Pose& pose, const Vel& twist, const std::string& frame,
                                   const std::string& child, const ros::Time& stamp);
geometry_msgs::Twist twist_to_ros(const Vel& v);
Pose pose_from_ros(const geometry_msgs::Pose& p);
geometry_msgs::Pose pose_to_ros(const Pose& p);
Pose pose_from_ros(const geometry_msgs::Transform& t);
geometry_msgs::Transform transform_to_ros(const Pose& p);
nav_msgs::Path path_to_ros(const std::vector<Pose>& poses, const std::string& frame, const ros::Time& stamp);

/// Every private parameter of this node as `name = text` settings for the declared
/// options: names with '/' become '.', values become the text the CLI would take
/// (numbers, true/false, names). `skip`: the node's own string parameters (read
/// directly). Throws std::invalid_argument("~name: ...") for a list or a map.
std::vector<std::pair<std::string, std::string>> private_settings(const std::vector<std::string>& skip);

}  // namespace chargenav::ros1
