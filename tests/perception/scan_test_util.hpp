#pragma once
/// A lidar scan ray-cast against a grid, for tests that need scans without the
/// simulator (tests/perception, tests/fusion).
#include <cmath>
#include <numbers>

#include "chargenav/core/random.hpp"
#include "chargenav/perception/ray_cast.hpp"
#include "chargenav/perception/scan.hpp"

namespace chargenav::test {

/// A 360-beam, 8 m scan of `world` (its edge blocked) taken at `pose`, stamped `stamp`;
/// with `noise`, every return gets N(0, sigma) of range noise.
inline LaserScan grid_scan(const GridMap& world, const Pose2& pose, double stamp = 0.0, Rng* noise = nullptr,
                           double sigma = 0.0) {
  LaserScan s;
  s.stamp = stamp;
  s.angle_min = -std::numbers::pi;
  s.angle_increment = 2.0 * std::numbers::pi / 360.0;
  s.range_min = 0.05;
  s.range_max = 8.0;
  for (int i = 0; i < 360; ++i) {
    const double a = pose.theta + s.angle_min + i * s.angle_increment;
    double r = cast_ray_grid(world, pose.position(), Vec2{std::cos(a), std::sin(a)}, s.range_max);
    if (noise != nullptr && std::isfinite(r)) r += noise->normal(0.0, sigma);
    s.ranges.push_back(r);
  }
  return s;
}

}  // namespace chargenav::test
