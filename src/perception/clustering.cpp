#include "chargenav/perception/clustering.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <numbers>
#include <string>

#include "chargenav/core/error.hpp"
#include "chargenav/core/options.hpp"
#include "chargenav/grid/clearance.hpp"

namespace chargenav {

void ClusterOptions::validate() const {
  require_positive(max_gap_m, "cluster.max_gap_m");
  require_count(min_points, 1, 1'000'000'000, "cluster.min_points");
  require_positive(max_radius_m, "cluster.max_radius_m");
}

bool scan_wraps(const LaserScan& scan) noexcept {
  const double inc = std::abs(scan.angle_increment);
  if (!(inc > 0.0) || scan.size() < 2) return false;
  return static_cast<double>(scan.size()) * inc >= 2.0 * std::numbers::pi - 0.5 * inc;
}

namespace {

/// The detection of points [b0, e0) followed by [b1, e1) (the second range is empty
/// except for a cluster joined across the wrap), or false when it is filtered out.
bool make_detection(std::span<const ScanPoint> pts, std::size_t b0, std::size_t e0, std::size_t b1,
                    std::size_t e1, const ClusterOptions& opt, double stamp, Detection& d) {
  const std::size_t n = (e0 - b0) + (e1 - b1);
  if (n < static_cast<std::size_t>(opt.min_points)) return false;
  Vec2 sum{};
  for (std::size_t i = b0; i < e0; ++i) sum += pts[i].point;
  for (std::size_t i = b1; i < e1; ++i) sum += pts[i].point;
  const Vec2 c = sum / static_cast<double>(n);
  double r = 0.0;
  for (std::size_t i = b0; i < e0; ++i) r = std::max(r, distance(pts[i].point, c));
  for (std::size_t i = b1; i < e1; ++i) r = std::max(r, distance(pts[i].point, c));
  if (r > opt.max_radius_m) return false;
  d = Detection{c, r, static_cast<int>(n), stamp};
  return true;
}

}  // namespace

void cluster_returns(std::span<const ScanPoint> points, const ClusterOptions& opt, double stamp,
                     std::vector<Detection>& out, bool wraps) {
  opt.validate();
  out.clear();
  const std::size_t n = points.size();
  if (n == 0) return;
  auto gap = [&](std::size_t a, std::size_t b) { return distance(points[a].point, points[b].point) > opt.max_gap_m; };
  // The end of the first cluster.
  std::size_t first_end = 1;
  while (first_end < n && !gap(first_end - 1, first_end)) ++first_end;
  if (first_end == n) {  // one cluster: nothing to join
    Detection d;
    if (make_detection(points, 0, n, 0, 0, opt, stamp, d)) out.push_back(d);
    return;
  }
  // The start of the last cluster.
  std::size_t last_begin = n - 1;
  while (!gap(last_begin - 1, last_begin)) --last_begin;
  const bool join = wraps && !gap(n - 1, 0);
  Detection d;
  if (join) {
    if (make_detection(points, last_begin, n, 0, first_end, opt, stamp, d)) out.push_back(d);
  } else if (make_detection(points, 0, first_end, 0, 0, opt, stamp, d)) {
    out.push_back(d);
  }
  // The clusters in between, then the last one unless it was joined.
  std::size_t b = first_end;
  for (std::size_t i = first_end + 1; i <= last_begin; ++i) {
    if (i == last_begin || gap(i - 1, i)) {
      if (make_detection(points, b, i, 0, 0, opt, stamp, d)) out.push_back(d);
      b = i;
    }
  }
  if (!join && make_detection(points, last_begin, n, 0, 0, opt, stamp, d)) out.push_back(d);
}

void unexplained_returns(std::span<const ScanPoint> in, const GridMap& static_map, const DistanceField& field,
                         double tolerance_m, std::vector<ScanPoint>& out) {
  require_non_negative(tolerance_m, "unexplained_returns.tolerance_m");
  if (field.stride() != static_map.stride() || field.values().size() != static_map.padded_size())
    throw InvalidInput("unexplained_returns: the distance field is not of the map's size (stride " +
                       std::to_string(field.stride()) + ", map's " + std::to_string(static_map.stride()) + ")");
  out.clear();
  const double res = static_map.resolution();
  const Vec2 org = static_map.origin();
  // NB: the slack on top of res / sqrt(2) covers the field's round-off (its final sqrt
  // and scaling) so the two shortcuts never decide a point the exact test would not.
  const double half_diag = res * std::numbers::sqrt2 / 2.0 * (1.0 + 1e-12) + 1e-12 * (1.0 + tolerance_m);
  for (const ScanPoint& sp : in) {
    const Vec2 p = sp.point;
    const Cell c = static_map.world_to_cell(p);
    if (!static_map.in_bounds(c) || static_map.blocked(c) || static_map.near_edge(p, tolerance_m))
      continue;  // explained
    const double f = field.clearance(c);
    if (f > tolerance_m + half_diag) {  // +infinity (no obstacles) lands here too
      out.push_back(sp);
      continue;
    }
    if (f <= tolerance_m - half_diag) continue;
    // Exact: any obstacle square within tolerance_m of p lies in this window of cells.
    const int x0 = std::max(0, static_cast<int>(std::floor((p.x - tolerance_m - org.x) / res)) - 1);
    const int x1 = std::min(static_map.width() - 1, static_cast<int>(std::floor((p.x + tolerance_m - org.x) / res)) + 1);
    const int y0 = std::max(0, static_cast<int>(std::floor((p.y - tolerance_m - org.y) / res)) - 1);
    const int y1 = std::min(static_map.height() - 1, static_cast<int>(std::floor((p.y + tolerance_m - org.y) / res)) + 1);
    bool explained = false;
    for (int y = y0; y <= y1 && !explained; ++y)
      for (int x = x0; x <= x1; ++x) {
        if (!static_map.blocked(Cell{x, y})) continue;
        const Vec2 lo{org.x + x * res, org.y + y * res};
        if (point_box_distance(p, lo, lo + Vec2{res, res}) <= tolerance_m) {
          explained = true;
          break;
        }
      }
    if (!explained) out.push_back(sp);
  }
}

}  // namespace chargenav
