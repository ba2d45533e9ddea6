#pragma once
/// Localisation against the static map: a lidar scan matched to the map the robot
/// started with (docs/perception.md, "Scan matching").
///
/// The pose a robot is given drifts (odometry) and jitters (localisation noise); the
/// static map does not. A scan taken at the true pose lies on the map's walls, so the
/// pose that puts the returns on the walls is the true one, up to what the walls in
/// view constrain. This is the likelihood-field idea of AMCL (Thrun et al.,
/// Probabilistic Robotics, 6.4) solved as a small least-squares problem instead of by
/// particles: minimise over the pose x = (x, y, theta)
///
///     E(x) = sum_i w_i d(T(x) p_i)^2 / sigma_r^2 + (x - x0)^T P^-1 (x - x0)
///
/// where p_i are the returns in the body frame, T(x) places them in the world, d is the
/// static map's signed distance field (bilinear between cell centres: 0 on the
/// obstacles' edges, where the returns lie), w_i a Huber weight, and
/// the prior (x0 the given pose, P = diag(sigma_xy^2, sigma_xy^2, sigma_theta^2))
/// keeps the directions the walls do not constrain (a long corridor's axis) where the
/// given pose puts them. Returns farther than `inlier_m` from every static obstacle
/// (unknown boxes, people, other robots) take no part. Gauss-Newton, a 3 x 3 solve per
/// iteration.
///
/// NB: the map is the *static* one (what the robot was given), never one with the
/// scan's own marks in it: marks are placed through the pose and would hold its error.
#include <cstddef>
#include <span>
#include <vector>

#include "chargenav/core/geometry.hpp"
#include "chargenav/grid/fields.hpp"
#include "chargenav/grid/grid_map.hpp"
#include "chargenav/perception/scan.hpp"

namespace chargenav {

struct ScanMatchOptions {
  /// Match scans against the static map and drive on the corrected pose. Used only when
  /// the controller is given scans; the ideal world (no scans) is unaffected.
  bool enabled = true;
  /// Returns whose distance to the static map, at the current guess, exceeds this (m)
  /// are not map returns (unknown or moving objects) and are left out, > 0.
  double inlier_m = 0.3;
  /// Huber threshold on a return's distance (m), > 0: beyond it a return pulls with a
  /// constant force (range noise, corners, small unmapped objects next to walls).
  double huber_m = 0.05;
  /// The residual's standard deviation (m), > 0: range noise plus the map's cells.
  double sigma_range_m = 0.03;
  /// The prior's standard deviations around the given pose (m, rad), > 0.
  double prior_sigma_m = 0.2;
  double prior_sigma_rad = 0.05;
  /// A second, weak prior (m, rad), > 0, around the `anchor` pose given to match() (the
  /// controller's uncorrected estimate): the correction stays near the estimate's own
  /// error, so that a direction no wall constrains (along a corridor, or a wall with a
  /// moving object beside it) does not creep scan after scan.
  double anchor_sigma_m = 0.3;
  double anchor_sigma_rad = 0.1;
  /// Gauss-Newton iterations (>= 1); it stops earlier once a step moves less than 1 mm
  /// and 0.001 rad.
  int iterations = 8;
  /// Fewer inliers than this: no match (the pose is kept), >= 3.
  int min_inliers = 30;
  /// Every `beam_stride`-th beam is used (>= 1).
  int beam_stride = 2;
  /// A match that moves the pose more than these (m, rad) from the given one is
  /// refused (a wrong wall: kept pose), > 0.
  double max_correction_m = 0.5;
  double max_correction_rad = 0.2;
  /// The fraction of each match's correction the controller takes (in (0, 1]): one
  /// noisy match moves the pose by part of its error only.
  double gain = 0.5;
  /// Throws InvalidInput naming the field ("localisation.inlier_m: ...").
  void validate() const;
};

/// A disc whose returns take no part in a match (a tracked moving obstacle).
struct ExclusionDisc {
  Vec2 centre{};
  double radius = 0.0;
};

/// One scan's match.
struct ScanMatch {
  bool ok = false;      ///< enough inliers and a correction within bounds
  Pose2 pose{};         ///< the matched pose (the given one when !ok)
  int inliers = 0;      ///< returns used at the last iteration
  double rms_m = 0.0;   ///< root mean square of their distances to the map (m)
  int iterations = 0;
};

/// Matches scans against one static map (immutable; the field is computed once).
class ScanMatcher {
 public:
  ScanMatcher() = default;
  /// `map`: the static map (any resolution; a fine one, 0.05 m, matches best). Its edge
  /// counts as a wall (a lidar sees the edge of a GridMap as one).
  explicit ScanMatcher(const GridMap& map);
  bool empty() const noexcept { return map_.width() == 0; }
  /// The map matched against: the given one inside a ring of obstacle cells.
  const GridMap& map() const noexcept { return map_; }
  /// The pose near `guess` that best puts the scan's returns on the static map (see the
  /// file comment). The scan's beams are in the body frame of the pose it was taken at.
  /// `anchor`: the pose of the weak prior (ScanMatchOptions::anchor_sigma_m; the guess
  /// itself when null). Returns within an `exclude` disc (placed through the guess) are
  /// left out. No allocation once the scratch has grown to the scan's size.
  ScanMatch match(const LaserScan& scan, const Pose2& guess, const ScanMatchOptions& opt, const Pose2* anchor = nullptr,
                  std::span<const ExclusionDisc> exclude = {});
  /// The signed distance d (m; < 0 inside an obstacle) and its gradient at world point p,
  /// bilinear between cell centres (off the map or without obstacles: +infinity and 0).
  double distance(Vec2 p, Vec2* gradient = nullptr) const noexcept;

 private:
  GridMap map_;
  /// The signed distance of every cell centre (row-major, unpadded): + to the nearest
  /// obstacle square from a free cell, - to the nearest free square from an obstacle cell.
  std::vector<double> sdf_;
  bool has_obstacles_ = false;
  std::vector<Vec2> body_;  ///< the used returns in the body frame (scratch)
};

}  // namespace chargenav
