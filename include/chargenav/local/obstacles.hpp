#pragma once
/// What the local planner knows about obstacles, and the clearance functions its
/// inner loop uses (docs/dwa.md, "Obstacle view").
///
/// Static obstacles: the occupancy the robot *knows* (a GridMap the simulator
/// updates as it senses unknown obstacles) and that map's DistanceField. The inner
/// loop reads a conservative lower bound of the exact distance from the field (no
/// exact geometry per point). Moving obstacles: circles or axis-aligned squares
/// with a constant velocity; their distances are exact.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <span>

#include "chargenav/core/geometry.hpp"
#include "chargenav/grid/fields.hpp"
#include "chargenav/grid/grid_map.hpp"

namespace chargenav {

enum class ObstacleShape {
  circle,  ///< `size` is the radius
  square,  ///< axis-aligned in the world frame; `size` is the half side
};

/// A moving obstacle with a constant velocity (the model the DWA predicts with).
struct MovingObstacle {
  Vec2 position{};  ///< world position now (m)
  Vec2 velocity{};  ///< world velocity (m/s)
  ObstacleShape shape = ObstacleShape::circle;
  double size = 0.3;  ///< radius or half side (m)
  /// How fast the predicted shape grows with the prediction time (m/s; >= 0; docs/dwa.md,
  /// "Uncertain obstacles"): at rollout time t the DWA keeps a clearance from the shape
  /// grown by growth_mps * t (its Minkowski sum with a disc of that radius), so a tracked
  /// obstacle whose velocity is uncertain claims the region it may reach. 0 for an
  /// obstacle known exactly (the ideal sensor). Read only where obstacles are predicted
  /// (DwaOptions::predict_moving).
  double growth_mps = 0.0;

  /// Position after `t` seconds at constant velocity.
  constexpr Vec2 position_at(double t) const noexcept { return position + velocity * t; }
  /// Radius of the smallest disc around `position` containing the shape.
  double bounding_radius() const noexcept {
    return shape == ObstacleShape::circle ? size : size * std::numbers::sqrt2;
  }
};

/// Exact signed distance (m) from point p to the obstacle's shape placed at `center`
/// (negative inside: minus the depth to the boundary). For a disc of radius R around
/// p subtract R: the disc-to-shape distance is exact for both shapes.
inline double signed_distance(const MovingObstacle& o, Vec2 center, Vec2 p) noexcept {
  const double dx = std::abs(p.x - center.x);
  const double dy = std::abs(p.y - center.y);
  if (o.shape == ObstacleShape::circle) return std::sqrt(dx * dx + dy * dy) - o.size;
  const double ex = dx - o.size;
  const double ey = dy - o.size;
  if (ex <= 0.0 && ey <= 0.0) return std::max(ex, ey);
  const double ux = std::max(ex, 0.0), uy = std::max(ey, 0.0);
  return std::sqrt(ux * ux + uy * uy);
}

/// How the static clearance lower bound is taken from the cell-centre field.
enum class StaticBound {
  /// D(cell) - half the cell diagonal: one load and a subtraction (default).
  half_diagonal,
  /// D(cell) - |p - centre(cell)|: tighter (the field is 1-Lipschitz), one sqrt more.
  centre_offset,
};

/// What the robot knows. Both pointers null = no static obstacles (and no map edge).
/// NB: `field` must be DistanceField::compute(*map) for the *current* map: the
/// simulator recomputes it when it adds sensed obstacles.
struct ObstacleView {
  const GridMap* map = nullptr;
  const DistanceField* field = nullptr;
  std::span<const MovingObstacle> moving{};
};

/// A conservative static clearance: lower_bound(p) <= exact distance from p to the
/// nearest obstacle square (and to the map edge when `outside_blocked`); <= 0 when p
/// is in an obstacle cell or outside the map (with `outside_blocked`).
///
/// Why it is a lower bound: the field holds the exact distance D(c) from the centre of
/// p's cell c; distance to a set is 1-Lipschitz, so d(p) >= D(c) - |p - centre(c)|
/// >= D(c) - res/sqrt(2).
class StaticClearance {
 public:
  StaticClearance() = default;  ///< no static obstacles: +infinity everywhere
  /// Throws InvalidInput when only one of map/field is given or their sizes differ.
  StaticClearance(const GridMap* map, const DistanceField* field, bool outside_blocked,
                  StaticBound bound = StaticBound::half_diagonal);

  bool empty() const noexcept { return values_ == nullptr; }
  /// L such that lower_bound(q') >= lower_bound(q) - |q - q'| - L for all q, q': the
  /// bound is the 1-Lipschitz exact distance minus at most one cell diagonal, so
  /// L = 2 * half diagonal (0 when empty). Lets callers skip poses safely.
  double lipschitz_slack() const noexcept { return values_ == nullptr ? 0.0 : 2.0 * half_diag_; }

  double lower_bound(Vec2 p) const noexcept {
    if (values_ == nullptr) return kInf;
    const double fx = (p.x - ox_) * inv_res_;
    const double fy = (p.y - oy_) * inv_res_;
    // NB: the comparisons are written so that NaN lands in the "outside" branch.
    if (!(fx >= 0.0 && fy >= 0.0 && fx < width_ && fy < height_)) return outside(fx, fy);
    const int cx = static_cast<int>(fx);
    const int cy = static_cast<int>(fy);
    const double d = values_[(cy + 1) * stride_ + cx + 1];
    double b;
    if (bound_ == StaticBound::half_diagonal) {
      b = d - half_diag_;
    } else {
      const double ux = (fx - cx - 0.5) * res_;
      const double uy = (fy - cy - 0.5) * res_;
      b = d - std::sqrt(ux * ux + uy * uy);
    }
    if (!outside_blocked_) return b;
    const double edge = res_ * std::min(std::min(fx, width_ - fx), std::min(fy, height_ - fy));
    return std::min(b, edge);
  }

 private:
  static constexpr double kInf = 1e300;
  double outside(double fx, double fy) const noexcept;

  const double* values_ = nullptr;
  int stride_ = 0;
  double width_ = 0.0, height_ = 0.0;  ///< in cells
  double ox_ = 0.0, oy_ = 0.0, res_ = 1.0, inv_res_ = 1.0, half_diag_ = 0.0;
  bool outside_blocked_ = true;
  StaticBound bound_ = StaticBound::half_diagonal;
};

}  // namespace chargenav
