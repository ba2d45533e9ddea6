#include "ros_convert.hpp"

#include <ros/ros.h>
#include <xmlrpcpp/XmlRpcValue.h>

#include <algorithm>
#include <cstdio>
#include <stdexcept>

namespace chargenav::ros1 {

namespace {
double yaw_of(const geometry_msgs::Quaternion& q) { return yaw_from_quaternion(q.x, q.y, q.z, q.w); }
geometry_msgs::Quaternion quaternion_of(double yaw) {
  double q[4];
  quaternion_from_yaw(yaw, q);
  geometry_msgs::Quaternion r;
  r.x = q[0];
  r.y = q[1];
  r.z = q[2];
  r.w = q[3];
  return r;
}
}  // namespace

GridData from_ros(const nav_msgs::OccupancyGrid& m) {
  GridData g;
  g.width = static_cast<int>(m.info.width);
  g.height = static_cast<int>(m.info.height);
  g.resolution = m.info.resolution;
  g.origin = pose_from_ros(m.info.origin);
  g.data = m.data;
  return g;
}

nav_msgs::OccupancyGrid to_ros(const GridData& m, const std::string& frame, const ros::Time& stamp) {
  nav_msgs::OccupancyGrid r;
  r.header.frame_id = frame;
  r.header.stamp = stamp;
  r.info.map_load_time = stamp;
  r.info.width = static_cast<unsigned>(m.width);
  r.info.height = static_cast<unsigned>(m.height);
  r.info.resolution = static_cast<float>(m.resolution);
  r.info.origin = pose_to_ros(m.origin);
  r.data = m.data;
  return r;
}

ScanData from_ros(const sensor_msgs::LaserScan& m) {
  ScanData s;
  s.stamp = m.header.stamp.toSec();
  s.angle_min = m.angle_min;
  s.angle_max = m.angle_max;
  s.angle_increment = m.angle_increment;
  s.range_min = m.range_min;
  s.range_max = m.range_max;
  s.ranges = m.ranges;
  return s;
}

sensor_msgs::LaserScan to_ros(const ScanData& s, const std::string& frame, const ros::Time& stamp) {
  sensor_msgs::LaserScan r;
  r.header.frame_id = frame;
  r.header.stamp = stamp;
  r.angle_min = static_cast<float>(s.angle_min);
  r.angle_max = static_cast<float>(s.angle_max);
  r.angle_increment = static_cast<float>(s.angle_increment);
  r.range_min = static_cast<float>(s.range_min);
  r.range_max = static_cast<float>(s.range_max);
  r.ranges = s.ranges;
  return r;
}

Vel twist_from_ros(const nav_msgs::Odometry& m) {
  return command_twist(m.twist.twist.linear.x, m.twist.twist.linear.y, m.twist.twist.angular.z);
}

nav_msgs::Odometry odometry_to_ros(const Pose& pose, const Vel& twist, const std::string& frame,
                                   const std::string& child, const ros::Time& stamp) {
  nav_msgs::Odometry r;
  r.header.frame_id = frame;
  r.header.stamp = stamp;
  r.child_frame_id = child;
  r.pose.pose = pose_to_ros(pose);
  r.twist.twist = twist_to_ros(twist);
  return r;
}

geometry_msgs::Twist twist_to_ros(const Vel& v) {
  geometry_msgs::Twist t;
  t.linear.x = v.vx;
  t.linear.y = v.vy;  // the Mecanum robot's lateral speed
  t.angular.z = v.wz;
  return t;
}

Pose pose_from_ros(const geometry_msgs::Pose& p) { return Pose{p.position.x, p.position.y, yaw_of(p.orientation)}; }

geometry_msgs::Pose pose_to_ros(const Pose& p) {
  geometry_msgs::Pose r;
  r.position.x = p.x;
  r.position.y = p.y;
  r.orientation = quaternion_of(p.yaw);
  return r;
}

Pose pose_from_ros(const geometry_msgs::Transform& t) {
  return Pose{t.translation.x, t.translation.y, yaw_of(t.rotation)};
}

geometry_msgs::Transform transform_to_ros(const Pose& p) {
  geometry_msgs::Transform t;
  t.translation.x = p.x;
  t.translation.y = p.y;
  t.rotation = quaternion_of(p.yaw);
  return t;
}

nav_msgs::Path path_to_ros(const std::vector<Pose>& poses, const std::string& frame, const ros::Time& stamp) {
  nav_msgs::Path path;
  path.header.frame_id = frame;
  path.header.stamp = stamp;
  for (const Pose& p : poses) {
    geometry_msgs::PoseStamped ps;
    ps.header = path.header;
    ps.pose = pose_to_ros(p);
    path.poses.push_back(ps);
  }
  return path;
}

namespace {
std::string value_text(XmlRpc::XmlRpcValue& v, const std::string& name) {
  switch (v.getType()) {
    case XmlRpc::XmlRpcValue::TypeBoolean: return static_cast<bool>(v) ? "true" : "false";
    case XmlRpc::XmlRpcValue::TypeInt: return std::to_string(static_cast<int>(v));
    case XmlRpc::XmlRpcValue::TypeDouble: {
      char buf[64];
      std::snprintf(buf, sizeof buf, "%.17g", static_cast<double>(v));
      return buf;
    }
    case XmlRpc::XmlRpcValue::TypeString: return static_cast<std::string>(v);
    default: break;
  }
  throw std::invalid_argument("~" + name + ": expected a number, true/false or a name (docs/ros.md), got a list or a map");
}
}  // namespace

std::vector<std::pair<std::string, std::string>> private_settings(const std::vector<std::string>& skip) {
  std::vector<std::string> names;
  ros::param::getParamNames(names);
  const std::string prefix = ros::this_node::getName() + "/";
  std::sort(names.begin(), names.end());
  std::vector<std::pair<std::string, std::string>> out;
  for (const std::string& full : names) {
    if (full.rfind(prefix, 0) != 0) continue;
    const std::string rel = full.substr(prefix.size());
    if (std::find(skip.begin(), skip.end(), rel) != skip.end()) continue;
    XmlRpc::XmlRpcValue v;
    if (!ros::param::get(full, v)) continue;
    std::string dotted = rel;
    std::replace(dotted.begin(), dotted.end(), '/', '.');
    out.emplace_back(dotted, value_text(v, rel));
  }
  return out;
}

}  // namespace chargenav::ros1
