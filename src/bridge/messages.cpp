#include "chargenav/bridge/messages.hpp"

#include <cmath>
#include <string>

#include "chargenav/core/error.hpp"
#include "chargenav/core/options.hpp"

namespace chargenav {

Quaternion quaternion_from_yaw(double yaw) noexcept {
  return Quaternion{0.0, 0.0, std::sin(0.5 * yaw), std::cos(0.5 * yaw)};
}

double yaw_from_quaternion(const Quaternion& q) noexcept {
  // The heading of the rotated body x axis projected on the plane (roll and pitch ignored).
  const double n = q.x * q.x + q.y * q.y + q.z * q.z + q.w * q.w;
  if (!(n > 0.0)) return 0.0;
  const double fx = 1.0 - 2.0 * (q.y * q.y + q.z * q.z) / n;
  const double fy = 2.0 * (q.x * q.y + q.w * q.z) / n;
  if (fx == 0.0 && fy == 0.0) return 0.0;
  return wrap_angle(std::atan2(fy, fx));
}

void GridConversionOptions::validate() const {
  require_bounds(free_thresh, OptionBounds::closed(0.0, 1.0), "grid.free_thresh");
  require_bounds(occupied_thresh, OptionBounds::closed(0.0, 1.0), "grid.occupied_thresh");
  require_ordered(free_thresh, occupied_thresh, "grid.free_thresh", "grid.occupied_thresh");
}

ConvertedGrid grid_from_message(const OccupancyGridMsg& msg, const GridConversionOptions& opt) {
  opt.validate();
  require_count(msg.width, 1, 1 << 20, "map.info.width");
  require_count(msg.height, 1, 1 << 20, "map.info.height");
  require_positive(msg.resolution, "map.info.resolution");
  require_finite(msg.origin.x, "map.info.origin.position.x");
  require_finite(msg.origin.y, "map.info.origin.position.y");
  if (std::abs(wrap_angle(msg.origin.theta)) > 1e-9)
    option_error("map.info.origin.yaw", "0 (chargenav's grids are axis-aligned)", format_option_number(msg.origin.theta));
  const std::size_t n = static_cast<std::size_t>(msg.width) * static_cast<std::size_t>(msg.height);
  if (msg.data.size() != n)
    option_error("map.data", "width x height = " + std::to_string(n) + " values",
                 std::to_string(msg.data.size()) + " values");
  ConvertedGrid out{GridMap(msg.width, msg.height, msg.resolution, msg.origin.position()), {}};
  for (std::size_t i = 0; i < n; ++i) {
    const int v = msg.data[i];
    if (v < -1 || v > 100)
      option_error("map.data[" + std::to_string(i) + "]", "an occupancy in 0..100 or -1 (unknown)", std::to_string(v));
    const Cell c{static_cast<int>(i % static_cast<std::size_t>(msg.width)),
                 static_cast<int>(i / static_cast<std::size_t>(msg.width))};
    const double p = v / 100.0;
    bool blocked = false, unknown = false;
    if (v < 0) unknown = true;
    else if (p > opt.occupied_thresh) blocked = true;
    else if (!(p < opt.free_thresh)) unknown = true;
    if (unknown) {
      if (out.unknown.empty()) out.unknown.assign(n, 0);
      out.unknown[i] = 1;
      blocked = opt.unknown == UnknownCells::blocked;
    }
    if (blocked) out.grid.set_blocked(c);
  }
  return out;
}

OccupancyGridMsg grid_to_message(const GridMap& map, std::span<const std::uint8_t> unknown) {
  OccupancyGridMsg m;
  m.width = map.width();
  m.height = map.height();
  m.resolution = map.resolution();
  m.origin = Pose2{map.origin().x, map.origin().y, 0.0};
  const std::size_t n = map.cell_count();
  if (!unknown.empty() && unknown.size() != n)
    option_error("unknown", std::to_string(n) + " bytes (one per cell)", std::to_string(unknown.size()));
  m.data.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const Cell c{static_cast<int>(i % static_cast<std::size_t>(m.width)), static_cast<int>(i / static_cast<std::size_t>(m.width))};
    m.data[i] = !unknown.empty() && unknown[i] != 0 ? std::int8_t{-1} : map.blocked(c) ? std::int8_t{100} : std::int8_t{0};
  }
  return m;
}

LaserScan scan_from_message(const LaserScanMsg& msg) {
  if (!std::isfinite(msg.angle_increment) || msg.angle_increment == 0.0)
    option_error("scan.angle_increment", "a finite nonzero angle (rad)", format_option_number(msg.angle_increment));
  require_finite(msg.angle_min, "scan.angle_min");
  require_non_negative(msg.range_min, "scan.range_min");
  if (!(msg.range_max > msg.range_min))
    option_error("scan.range_max", "a range above range_min (" + format_option_number(msg.range_min) + ")",
                 format_option_number(msg.range_max));
  LaserScan s;
  s.stamp = msg.stamp;
  s.angle_min = msg.angle_min;
  s.angle_increment = msg.angle_increment;
  s.range_min = msg.range_min;
  s.range_max = msg.range_max;
  s.ranges.assign(msg.ranges.begin(), msg.ranges.end());
  return s;
}

void scan_detections(const LaserScan& scan, const Pose2& pose, const ClusterOptions& opt,
                     std::vector<ScanPoint>& points, std::vector<Detection>& out) {
  scan_points(scan, pose, points);
  cluster_returns(points, opt, scan.stamp, out, scan_wraps(scan));
}

OdometryState odometry_from_message(const OdometryMsg& msg) noexcept {
  return OdometryState{Pose2{msg.position.x, msg.position.y, yaw_from_quaternion(msg.orientation)},
                       Twist2{msg.linear.x, msg.linear.y, msg.angular_z}};
}

OdometryMsg odometry_to_message(double stamp, const Pose2& pose, const Twist2& body_twist) noexcept {
  OdometryMsg m;
  m.stamp = stamp;
  m.position = pose.position();
  m.orientation = quaternion_from_yaw(pose.theta);
  m.linear = Vec2{body_twist.vx, body_twist.vy};
  m.angular_z = body_twist.wz;
  return m;
}

namespace {
double finite_or_zero(double v) noexcept { return std::isfinite(v) ? v : 0.0; }
}  // namespace

TwistMsg twist_to_command(const Twist2& body) noexcept {
  TwistMsg m;
  m.linear_x = finite_or_zero(body.vx);
  m.linear_y = finite_or_zero(body.vy);
  m.angular_z = finite_or_zero(body.wz);
  return m;
}

Twist2 command_to_twist(const TwistMsg& msg) noexcept {
  return Twist2{finite_or_zero(msg.linear_x), finite_or_zero(msg.linear_y), finite_or_zero(msg.angular_z)};
}

PathPoses path_poses(std::span<const Vec2> path) {
  PathPoses out(path.size());
  double heading = 0.0;
  // Backwards: each vertex takes the heading of the next distinct segment; the last
  // vertex that of the segment reaching it.
  for (std::size_t k = path.size(); k-- > 0;) {
    const std::size_t j = k + 1 < path.size() ? k + 1 : k;
    const std::size_t i = j == k ? (k > 0 ? k - 1 : k) : k;
    const Vec2 d = path[j] - path[i];
    if (norm(d) > 0.0) heading = std::atan2(d.y, d.x);
    out[k] = Pose2{path[k].x, path[k].y, heading};
  }
  return out;
}

Pose2 compose(const Pose2& a, const Pose2& b) noexcept {
  const double c = std::cos(a.theta), s = std::sin(a.theta);
  return Pose2{a.x + c * b.x - s * b.y, a.y + s * b.x + c * b.y, wrap_angle(a.theta + b.theta)};
}

Pose2 inverse(const Pose2& a) noexcept {
  const double c = std::cos(a.theta), s = std::sin(a.theta);
  return Pose2{-(c * a.x + s * a.y), -(-s * a.x + c * a.y), wrap_angle(-a.theta)};
}

}  // namespace chargenav
