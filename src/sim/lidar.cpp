#include "chargenav/sim/lidar.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <string>

#include "chargenav/core/options.hpp"
#include "chargenav/perception/ray_cast.hpp"

namespace chargenav {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kTwoPi = 2.0 * std::numbers::pi;

/// The ray's distance to one moving shape (+infinity: missed).
double ray_shape(Vec2 from, Vec2 dir, const MovingObstacle& o) noexcept {
  if (o.shape == ObstacleShape::circle) return ray_circle(from, dir, o.position, o.size);
  const Vec2 h{o.size, o.size};
  return ray_box(from, dir, o.position - h, o.position + h);
}
}  // namespace

void LidarOptions::validate() const {
  require_count(beams, 1, 1 << 20, "lidar.beams");
  require_option(std::isfinite(fov_rad) && fov_rad > 0.0 && fov_rad <= kTwoPi * (1.0 + 1e-12), "lidar.fov_rad",
                 "a number in (0, 2 pi]", fov_rad);
  require_positive(range_max_m, "lidar.range_max_m");
  require_non_negative(range_min_m, "lidar.range_min_m");
  require_option(range_min_m < range_max_m, "lidar.range_min_m", "a number < lidar.range_max_m", range_min_m);
  require_positive(rate_hz, "lidar.rate_hz");
  require_non_negative(range_noise_m, "lidar.range_noise_m");
  require_option(std::isfinite(dropout) && dropout >= 0.0 && dropout <= 1.0, "lidar.dropout", "a number in [0, 1]",
                 dropout);
}

SimulatedLidar::SimulatedLidar(LidarOptions opt, std::uint64_t seed) : opt_(opt), rng_(seed) {
  opt_.validate();
  const double n = static_cast<double>(opt_.beams);
  if (opt_.fov_rad >= kTwoPi * (1.0 - 1e-12)) {
    angle_min_ = -std::numbers::pi;
    angle_increment_ = kTwoPi / n;
  } else if (opt_.beams > 1) {
    angle_min_ = -0.5 * opt_.fov_rad;
    angle_increment_ = opt_.fov_rad / (n - 1.0);
  }
}

bool SimulatedLidar::due(double t) const noexcept { return !scanned_ || t >= next_ - 1e-6 * period(); }

double SimulatedLidar::true_range(const World& world, Vec2 from, Vec2 dir) const noexcept {
  double best = cast_ray_grid(world.grid(), from, dir, opt_.range_max_m, world.options().outside);
  for (const MovingObstacle& o : near_) best = std::min(best, ray_shape(from, dir, o));
  return best <= opt_.range_max_m ? best : kInf;
}

void SimulatedLidar::scan(const World& world, const Pose2& true_pose, double stamp, LaserScan& out) {
  out.stamp = stamp;
  out.angle_min = angle_min_;
  out.angle_increment = angle_increment_;
  out.range_min = opt_.range_min_m;
  out.range_max = opt_.range_max_m;
  out.ranges.resize(static_cast<std::size_t>(opt_.beams));
  // The moving shapes some point of which is within range: the others cannot be hit.
  const Vec2 from = true_pose.position();
  near_.clear();
  for (const MovingObstacle& o : world.moving())
    if (distance(o.position, from) - o.bounding_radius() <= opt_.range_max_m) near_.push_back(o);
  for (std::size_t i = 0; i < out.ranges.size(); ++i) {
    const double a = true_pose.theta + out.angle(i);
    const Vec2 dir{std::cos(a), std::sin(a)};
    const bool dropped = rng_.uniform() < opt_.dropout;
    const double noise = rng_.normal(0.0, opt_.range_noise_m);
    const double r = true_range(world, from, dir);
    if (dropped) out.ranges[i] = std::numeric_limits<double>::quiet_NaN();
    else if (r == kInf || r < opt_.range_min_m) out.ranges[i] = r;
    else out.ranges[i] = std::clamp(r + noise, opt_.range_min_m, opt_.range_max_m);
  }
  // The schedule: t_first + k period (due()). A scan off the schedule (before it is
  // due) leaves the schedule as it is.
  if (!scanned_) {
    next_ = stamp + period();
    scanned_ = true;
  } else if (due(stamp)) {
    next_ += period();
    if (next_ <= stamp) next_ = stamp + period();  // fell more than a period behind
  }
}

}  // namespace chargenav
