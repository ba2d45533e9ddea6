#pragma once
/// Independent checks for paths planned for a disc robot: a brute force over the
/// obstacle squares near each segment (no DistanceField, no ClearanceQuery), and
/// the distance to the map's outer edge.
#include <algorithm>
#include <cmath>
#include <limits>
#include <span>

#include "chargenav/core/geometry.hpp"
#include "chargenav/grid/clearance.hpp"
#include "chargenav/grid/grid_map.hpp"

namespace chargenav::test {

/// Smallest distance from any segment of `path` to any obstacle square of `map` or
/// to the map's outer edge, computed by brute force: for each segment, every
/// obstacle cell in its bounding box grown by `reach` m is measured exactly
/// (segment_box_distance). Distances beyond `reach` are reported as `reach`.
inline double brute_force_min_clearance(const GridMap& map, std::span<const Vec2> path, double reach) {
  const double res = map.resolution();
  const Vec2 o = map.origin();
  const double W = map.width() * res, H = map.height() * res;
  double best = reach;
  auto edge = [&](Vec2 p) { return std::min({p.x - o.x, o.x + W - p.x, p.y - o.y, o.y + H - p.y}); };
  for (std::size_t i = 0; i < path.size(); ++i) {
    // The edge's half-planes: the distance is linear along a segment, so the
    // vertices bound it.
    best = std::min(best, edge(path[i]));
    if (i + 1 == path.size() && path.size() > 1) break;
    const Vec2 a = path[i], b = path.size() > 1 ? path[i + 1] : path[i];
    const double x0 = std::min(a.x, b.x) - reach, x1 = std::max(a.x, b.x) + reach;
    const double y0 = std::min(a.y, b.y) - reach, y1 = std::max(a.y, b.y) + reach;
    const int cx0 = std::max(0, static_cast<int>(std::floor((x0 - o.x) / res)));
    const int cx1 = std::min(map.width() - 1, static_cast<int>(std::floor((x1 - o.x) / res)));
    const int cy0 = std::max(0, static_cast<int>(std::floor((y0 - o.y) / res)));
    const int cy1 = std::min(map.height() - 1, static_cast<int>(std::floor((y1 - o.y) / res)));
    for (int y = cy0; y <= cy1; ++y)
      for (int x = cx0; x <= cx1; ++x) {
        if (!map.blocked({x, y})) continue;
        const Vec2 lo{o.x + x * res, o.y + y * res};
        best = std::min(best, segment_box_distance(a, b, lo, lo + Vec2{res, res}));
      }
  }
  return best;
}

}  // namespace chargenav::test
