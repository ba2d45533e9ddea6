#pragma once
/// A simulated 2D lidar with occlusion (docs/perception.md, "Lidar").
///
/// Mounted at the robot's centre facing +x (perception/scan.hpp). Beam i points at
/// theta + angle_min + i angle_increment in the world; its true range is the nearest
/// hit (occlusion) among the true static grid (World::grid(), with the map's edge as
/// a wall when the world's outside is blocked) and every moving shape (circles and
/// axis-aligned squares), all by exact ray casting (perception/ray_cast.hpp). Then:
/// - no hit within range_max: +infinity (ROS: nothing within range);
/// - a hit closer than range_min (the robot touching something): the true range,
///   which LaserScan::valid() rejects (ROS drivers report such returns below range_min);
/// - otherwise range + N(0, range_noise_m), clamped to [range_min, range_max];
/// - with probability `dropout` the beam returns nothing: NaN.
///
/// NB: determinism. Every beam draws exactly one uniform (dropout) and one normal
/// (noise) from the lidar's Rng, in beam order, whatever it hits: the same seed gives
/// the same noise sequence on any layout, so two runs differing only in the world
/// see the same noise.
#include <cstdint>
#include <numbers>
#include <vector>

#include "chargenav/core/geometry.hpp"
#include "chargenav/core/random.hpp"
#include "chargenav/local/obstacles.hpp"
#include "chargenav/perception/scan.hpp"
#include "chargenav/sim/world.hpp"

namespace chargenav {

struct LidarOptions {
  /// Beams per scan, >= 1 (a 1 degree lidar: 360).
  int beams = 360;
  /// Field of view (rad), in (0, 2 pi]. A full circle spaces N beams 2 pi / N apart from
  /// -pi (no duplicate beam at +pi); a partial one spans [-fov/2, fov/2] with beams on
  /// both ends (fov / (N - 1) apart; one beam looks straight ahead).
  double fov_rad = 2.0 * std::numbers::pi;
  /// Returns closer than this are invalid (m), >= 0 and < range_max_m.
  double range_min_m = 0.05;
  /// Farthest return (m), > 0 and finite (a small indoor lidar: 8 m).
  double range_max_m = 8.0;
  /// Scans per second, > 0 (due() schedules them; a typical 2D lidar: 10 Hz).
  double rate_hz = 10.0;
  /// Standard deviation of the Gaussian range noise (m), >= 0 (1 cm, a typical
  /// datasheet figure).
  double range_noise_m = 0.01;
  /// Probability in [0, 1] that a beam returns nothing (NaN).
  double dropout = 0.0;

  /// Throws InvalidInput naming the field ("lidar.beams: expected ..., got 0").
  void validate() const;
};

class SimulatedLidar {
 public:
  /// Validates `opt`; `seed` draws every beam's noise and dropout.
  SimulatedLidar(LidarOptions opt, std::uint64_t seed);

  const LidarOptions& options() const noexcept { return opt_; }
  /// Period between scans, 1 / rate_hz (s).
  double period() const noexcept { return 1.0 / opt_.rate_hz; }

  /// True when a scan is due at time t (s): no scan yet, or t has reached the next
  /// scheduled time. The schedule is t_first + k period: a control loop whose period
  /// is shorter than the lidar's scans on the first tick at or after each scheduled
  /// time (a 20 Hz loop and a 10 Hz lidar: every second tick), so the mean rate is
  /// rate_hz; a loop slower than the lidar scans every tick. NB: a tolerance of 1e-6
  /// periods absorbs the round-off of summed control steps (0.1 + 0.05 + 0.05...).
  bool due(double t) const noexcept;

  /// Casts every beam from `true_pose` in `world` at time `stamp` (the world's current
  /// moving obstacles are used as they are) into `out` (its ranges reuse their
  /// capacity: no allocation after the first scan). Schedules the next scan (due()).
  void scan(const World& world, const Pose2& true_pose, double stamp, LaserScan& out);

  /// The noise-free true range of one world-frame ray (m; +infinity beyond
  /// range_max): the nearest of the grid and the moving shapes.
  double true_range(const World& world, Vec2 from, Vec2 dir) const noexcept;

 private:
  LidarOptions opt_;
  Rng rng_;
  double angle_min_ = 0.0, angle_increment_ = 0.0;
  bool scanned_ = false;
  double next_ = 0.0;  ///< next scheduled scan time (s)
  std::vector<MovingObstacle> near_;  ///< this scan's moving shapes within reach
};

}  // namespace chargenav
