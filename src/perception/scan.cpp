#include "chargenav/perception/scan.hpp"

#include <cmath>

namespace chargenav {

bool LaserScan::valid(std::size_t i) const noexcept {
  if (i >= ranges.size()) return false;
  const double r = ranges[i];
  // NB: written so that NaN is invalid.
  return std::isfinite(r) && r >= range_min && r <= range_max;
}

void scan_points(const LaserScan& scan, const Pose2& pose, std::vector<ScanPoint>& out) {
  out.clear();
  out.reserve(scan.size());
  for (std::size_t i = 0; i < scan.size(); ++i) {
    if (!scan.valid(i)) continue;
    const double a = pose.theta + scan.angle(i);
    const double r = scan.ranges[i];
    out.push_back(ScanPoint{Vec2{pose.x + r * std::cos(a), pose.y + r * std::sin(a)}, i});
  }
}

}  // namespace chargenav
