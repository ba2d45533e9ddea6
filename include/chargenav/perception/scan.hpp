#pragma once
/// A planar laser scan (the shape of sensor_msgs/LaserScan) and its returns in the
/// world frame (docs/perception.md).
///
/// Beam i points at angle angle_min + i * angle_increment in the sensor frame (the
/// robot's body frame: chargenav mounts the lidar at the robot's centre, facing +x).
/// A range that is not finite, or lies outside [range_min, range_max], is no return
/// (ROS's convention: +inf for "nothing within range", NaN for a dropped beam).
#include <cstddef>
#include <span>
#include <vector>

#include "chargenav/core/geometry.hpp"

namespace chargenav {

struct LaserScan {
  double stamp = 0.0;           ///< time of the scan (s)
  double angle_min = 0.0;       ///< angle of beam 0 in the body frame (rad)
  double angle_increment = 0.0; ///< angle between consecutive beams (rad)
  double range_min = 0.0;       ///< returns closer than this are invalid (m)
  double range_max = 0.0;       ///< returns farther than this are invalid (m)
  std::vector<double> ranges;   ///< one per beam (m); see the file comment for "no return"

  std::size_t size() const noexcept { return ranges.size(); }
  /// Angle of beam i in the body frame (rad).
  double angle(std::size_t i) const noexcept { return angle_min + static_cast<double>(i) * angle_increment; }
  /// True when beam i has a valid return.
  bool valid(std::size_t i) const noexcept;
};

/// One valid return of a scan placed in the world through a pose.
struct ScanPoint {
  Vec2 point{};          ///< world position of the return (m)
  std::size_t beam = 0;  ///< index of the beam in the scan
};

/// The valid returns of `scan` placed in the world through `pose` (the robot's pose,
/// estimated or true), in beam order, appended to `out` after clearing it.
void scan_points(const LaserScan& scan, const Pose2& pose, std::vector<ScanPoint>& out);

}  // namespace chargenav
