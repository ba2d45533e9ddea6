#pragma once
/// The global path as the local planner sees it: a polyline with cumulative arc
/// length, and projections onto it (restricted to an arc-length window, so a path
/// that doubles back near itself does not make the projection jump).
#include <span>
#include <vector>

#include "chargenav/core/geometry.hpp"

namespace chargenav {

struct PathProjection {
  double s = 0.0;         ///< arc length (m) of the nearest path point from the path start
  double distance = 0.0;  ///< Euclidean distance (m) from the query to that point
  Vec2 point{};           ///< the nearest path point
  int segment = 0;        ///< index of the segment [p_i, p_i+1] it lies on (-1: empty path)
};

/// One segment of a path window, precomputed for division-free projections.
struct PathSegment {
  Vec2 a{};                ///< start point
  Vec2 ab{};               ///< end - start
  double inv_len2 = 0.0;   ///< 1 / |ab|^2 (0 for a single-point window)
  double s_a = 0.0;        ///< arc length at a
  double len = 0.0;        ///< |ab|
  int segment = 0;         ///< index of the path segment it is (part of)
};

/// A run of consecutive PathSegments with a rectangle holding their points, oriented
/// along the run's chord (so a straight run's rectangle is the run itself): lets a
/// projection skip segments that cannot be nearest (GlobalPath::project_onto with blocks).
struct PathBlock {
  Vec2 origin{};            ///< the run's first point
  Vec2 u{1.0, 0.0};         ///< unit direction of the chord (x axis for a degenerate run)
  double t0 = 0.0, t1 = 0.0;  ///< extent along u of the points, relative to origin
  double w0 = 0.0, w1 = 0.0;  ///< extent across u (cross(u, q))
  int begin = 0, end = 0;   ///< segments [begin, end)
};

class GlobalPath {
 public:
  GlobalPath() = default;  ///< empty: length 0, nothing to project onto
  /// Consecutive duplicate points are dropped. Throws InvalidInput for non-finite
  /// coordinates (naming the index).
  explicit GlobalPath(std::vector<Vec2> points);

  bool empty() const noexcept { return points_.empty(); }
  std::span<const Vec2> points() const noexcept { return points_; }
  /// Cumulative arc length at each vertex (arc_lengths()[0] == 0).
  std::span<const double> arc_lengths() const noexcept { return s_; }
  double length() const noexcept { return s_.empty() ? 0.0 : s_.back(); }

  /// The point at arc length s (clamped to [0, length()]); {0, 0} on an empty path.
  Vec2 point_at(double s) const noexcept;
  /// Nearest point over the whole path (O(n)). On an empty path: empty_projection().
  PathProjection project(Vec2 p) const noexcept;
  /// Nearest point among the path points with arc length in [s_lo, s_hi]
  /// (the window is clamped to the path; O(log n + segments in the window)).
  /// On an empty path: empty_projection().
  PathProjection project(Vec2 p, double s_lo, double s_hi) const noexcept;

  /// The part of the path with arc length in [s_lo, s_hi] as segments (first and last
  /// clipped to the window), so that many points can be projected onto the same window
  /// without a division each: project_onto(window_segments(lo, hi), p) equals
  /// project(p, lo, hi) up to round-off. Clears `out`; an empty path gives no segments.
  void window_segments(double s_lo, double s_hi, std::vector<PathSegment>& out) const;
  /// Nearest point among the segments; no segments: empty_projection().
  static PathProjection project_onto(std::span<const PathSegment> segments, Vec2 p) noexcept;
  /// Clears `out` and fills it with blocks of `per_block` consecutive segments.
  static void block_segments(std::span<const PathSegment> segments, int per_block, std::vector<PathBlock>& out);
  /// The same result as project_onto(segments, p), bit for bit, visiting only the
  /// blocks whose rectangle can hold a point as near as segment `hint` (a previous query's
  /// nearest, e.g. a neighbouring trajectory's end; any value is valid): every skipped
  /// segment is farther than that one, so it is not the first nearest. `hint` is set to
  /// the result's index into `segments`.
  static PathProjection project_onto(std::span<const PathSegment> segments, std::span<const PathBlock> blocks,
                                     Vec2 p, int& hint) noexcept;
  /// "Nothing to project onto": s = 0, distance = +infinity, point = {0, 0}, segment = -1.
  static PathProjection empty_projection() noexcept;

 private:
  std::vector<Vec2> points_;
  std::vector<double> s_;
};

}  // namespace chargenav
