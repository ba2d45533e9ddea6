#pragma once
/// The middleware-free half of a robot adapter (docs/ros.md): the shapes of the ROS
/// messages a navigation node exchanges, as plain structs, and their conversions to and
/// from chargenav's types. A ROS 1 node (ros1/) or a ROS 2 node copies fields between
/// its messages and these structs and calls nothing else of the middleware; everything
/// with a rule in it (row order, thresholds, frames, the Mecanum's lateral axis) is here,
/// unit-tested without ROS (tests/bridge).
///
/// Frames (REP 105): `map` (the grid's frame), `odom` (smooth wheel odometry), `base_link`
/// (the robot's body: x forward, y left). Angles are yaw about +z, quaternions (x, y, z, w).
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "chargenav/core/geometry.hpp"
#include "chargenav/grid/grid_map.hpp"
#include "chargenav/grid/map_io.hpp"
#include "chargenav/perception/clustering.hpp"
#include "chargenav/perception/scan.hpp"
#include "chargenav/robot/kinematics.hpp"

namespace chargenav {

/// A unit quaternion (x, y, z, w), as geometry_msgs/Quaternion.
struct Quaternion {
  double x = 0.0, y = 0.0, z = 0.0, w = 1.0;
};
/// The rotation by `yaw` (rad) about +z.
Quaternion quaternion_from_yaw(double yaw) noexcept;
/// The yaw (rad, in (-pi, pi]) of `q`'s rotation projected on the plane (roll and pitch
/// ignored, as a planar robot does); `q` need not be normalised. A zero quaternion: 0.
double yaw_from_quaternion(const Quaternion& q) noexcept;

/// nav_msgs/OccupancyGrid's content: `data` row-major from row 0, which is the row at
/// origin.y (the bottom, as GridMap's row 0); each value an occupancy in percent
/// (0..100) or -1 for unknown.
struct OccupancyGridMsg {
  int width = 0, height = 0;
  double resolution = 0.0;  ///< m per cell
  Pose2 origin{};           ///< the pose of cell (0, 0)'s lower-left corner in the map frame
  std::vector<std::int8_t> data;
};

/// How occupancy values become blocked and free cells: map_server's defaults (a value
/// p = v / 100 above occupied_thresh is an obstacle, below free_thresh free, in between
/// unknown), and what unknown space is for the planner.
struct GridConversionOptions {
  double occupied_thresh = 0.65;
  double free_thresh = 0.196;
  UnknownCells unknown = UnknownCells::blocked;  ///< as load_ros_map's default
  /// Throws InvalidInput naming the field (thresholds outside [0, 1] or not free < occupied).
  void validate() const;
};

/// The grid and its unknown cells (one byte per cell, row-major from row 0; empty when
/// there are none), as load_ros_map gives them.
struct ConvertedGrid {
  GridMap grid;
  std::vector<std::uint8_t> unknown;
};

/// The message as a GridMap. Throws InvalidInput naming the field for a non-positive
/// size or resolution, data of the wrong length, a value outside -1..100, or a nonzero
/// origin yaw (GridMap is axis-aligned: "map.origin.yaw: expected 0, got 0.3").
ConvertedGrid grid_from_message(const OccupancyGridMsg& msg, const GridConversionOptions& opt = {});
/// The map as a message: 100 for blocked cells, 0 for free, -1 where `unknown` (one byte
/// per cell, or empty) is nonzero. grid_from_message(grid_to_message(m)) == m.
OccupancyGridMsg grid_to_message(const GridMap& map, std::span<const std::uint8_t> unknown = {});

/// sensor_msgs/LaserScan's content (the fields chargenav reads; the frame is the
/// robot's body frame: chargenav's lidar sits at the robot's centre facing +x).
struct LaserScanMsg {
  double stamp = 0.0;
  double angle_min = 0.0, angle_max = 0.0, angle_increment = 0.0;
  double range_min = 0.0, range_max = 0.0;
  std::vector<float> ranges;
};
/// The message as chargenav's LaserScan (ranges widened to double; NaN and +inf kept:
/// no return). Throws InvalidInput for a zero or non-finite angle_increment or a range
/// interval that is not 0 <= range_min < range_max.
LaserScan scan_from_message(const LaserScanMsg& msg);
/// The valid returns of `scan` in the map frame through the estimated `pose` (the robot's
/// pose in the map when the scan was taken), clustered into detections (positions
/// only) for the tracker, as perception's pipeline does: scan_points(), then
/// cluster_returns() (a full-turn scan wraps). `points` receives the returns.
void scan_detections(const LaserScan& scan, const Pose2& pose, const ClusterOptions& opt,
                     std::vector<ScanPoint>& points, std::vector<Detection>& out);

/// nav_msgs/Odometry's content: the pose of base_link in the odom frame and its twist in
/// base_link (ROS's convention: the twist is in child_frame_id).
struct OdometryMsg {
  double stamp = 0.0;
  Vec2 position{};
  Quaternion orientation{};
  Vec2 linear{};        ///< body-frame linear velocity (x forward, y left), m/s
  double angular_z = 0.0;  ///< rad/s
};
struct OdometryState {
  Pose2 pose{};    ///< in the odom frame
  Twist2 twist{};  ///< body frame (what the DWA's dynamic window is built around)
};
OdometryState odometry_from_message(const OdometryMsg& msg) noexcept;
OdometryMsg odometry_to_message(double stamp, const Pose2& pose, const Twist2& body_twist) noexcept;

/// geometry_msgs/Twist's content.
struct TwistMsg {
  double linear_x = 0.0, linear_y = 0.0, linear_z = 0.0;
  double angular_x = 0.0, angular_y = 0.0, angular_z = 0.0;
};
/// A body twist as a velocity command: vx -> linear.x, vy -> linear.y (the Mecanum
/// robot's lateral axis; 0 for a differential robot), wz -> angular.z, the rest 0.
/// Non-finite components become 0 (a command must never carry NaN to the motors).
TwistMsg twist_to_command(const Twist2& body) noexcept;
/// The body twist of a command (linear.x, linear.y, angular.z); non-finite -> 0.
Twist2 command_to_twist(const TwistMsg& msg) noexcept;

/// A pose of a nav_msgs/Path (x, y and the yaw of the path's tangent there).
using PathPoses = std::vector<Pose2>;
/// The path as poses: each vertex with the heading of the segment leaving it (the last:
/// of the segment reaching it; a single point: heading 0). Repeated points take the
/// heading of the next distinct segment.
PathPoses path_poses(std::span<const Vec2> path);

/// The composition a * b of planar transforms (b expressed in a's frame): map->odom
/// composed with odom->base_link gives map->base_link.
Pose2 compose(const Pose2& a, const Pose2& b) noexcept;
/// The inverse transform.
Pose2 inverse(const Pose2& a) noexcept;

}  // namespace chargenav
