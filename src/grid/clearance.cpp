#include "chargenav/grid/clearance.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>

#include "chargenav/core/error.hpp"
#include "core/segment_clip.hpp"

namespace chargenav {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

double point_segment_distance(Vec2 p, Vec2 a, Vec2 b) noexcept {
  const Vec2 d = b - a;
  const double dd = dot(d, d);
  double t = dd > 0.0 ? dot(p - a, d) / dd : 0.0;
  t = std::clamp(t, 0.0, 1.0);
  const Vec2 q = a + d * t - p;
  return std::sqrt(q.x * q.x + q.y * q.y);
}

/// Floating-point safety margin (m) for the field-based bounds around m: the
/// field and |m - c| carry ~1e-16 relative rounding; the margin is far larger and
/// still far below a cell, so it only ever widens the searched annulus a little.
double margin(Vec2 m, double res) noexcept { return 1e-6 * res + 1e-12 * (std::abs(m.x) + std::abs(m.y)); }

/// Clamps a (finite) double to [lo, hi] and converts it to int.
int clamp_to_int(double v, int lo, int hi) noexcept {
  if (v <= lo) return lo;
  if (v >= hi) return hi;
  return static_cast<int>(v);
}

/// Tests the obstacle cells whose square lies within r_out of m, skipping those
/// whose square comes closer than r_free (certified free by the field), and
/// lowers `best` to the smallest dist(x, y) found. Returns true once best == 0.
///
/// 1. Rows whose y-span is within r_out of m.
/// 2. In each row, the column range within r_out (one extra cell each side
///    absorbs rounding), minus the inner range within r_free (one cell less each
///    side, so a skipped cell is strictly inside).
template <class Dist>
bool scan_ring(const GridMap& map, Vec2 m, double r_free, double r_out, Dist dist, double& best) {
  const double res = map.resolution();
  const Vec2 o = map.origin();
  const int w = map.width();
  const int h = map.height();
  const int ms = map.stride();
  const std::uint8_t* occ = map.occupancy();
  const double rf2 = r_free > 0.0 ? r_free * r_free : -1.0;
  // 1. Rows.
  const int y_lo = clamp_to_int(std::floor((m.y - r_out - o.y) / res) - 1.0, 0, h - 1);
  const int y_hi = clamp_to_int(std::floor((m.y + r_out - o.y) / res) + 1.0, 0, h - 1);
  for (int y = y_lo; y <= y_hi; ++y) {
    const double row_lo = o.y + y * res;
    const double dy = std::max({row_lo - m.y, 0.0, m.y - (row_lo + res)});
    if (dy > r_out) continue;
    // 2. Columns.
    const double wo = std::sqrt(r_out * r_out - dy * dy);
    const int x_lo = clamp_to_int(std::floor((m.x - wo - o.x) / res) - 1.0, 0, w - 1);
    const int x_hi = clamp_to_int(std::floor((m.x + wo - o.x) / res) + 1.0, 0, w - 1);
    int in_lo = x_hi + 1;  // empty inner range by default
    int in_hi = x_hi;
    if (dy * dy < rf2) {
      const double wi = std::sqrt(rf2 - dy * dy);
      const double a = std::floor((m.x - wi - o.x) / res) + 1.0;
      const double b = std::floor((m.x + wi - o.x) / res) - 1.0;
      if (a <= b) {
        in_lo = clamp_to_int(a, x_lo, x_hi + 1);
        in_hi = clamp_to_int(b, x_lo - 1, x_hi);
      }
    }
    const std::uint8_t* orow = occ + static_cast<std::size_t>((y + 1) * ms + 1);
    auto test = [&](int x0, int x1) {
      for (int x = x0; x <= x1; ++x) {
        if (!orow[x]) continue;
        const double d = dist(x, y);
        if (d < best) {
          best = d;
          if (best <= 0.0) return true;
        }
      }
      return false;
    };
    if (in_lo > in_hi) {
      if (test(x_lo, x_hi)) return true;
    } else {
      if (test(x_lo, in_lo - 1)) return true;
      if (test(in_hi + 1, x_hi)) return true;
    }
  }
  return false;
}

void check_finite(Vec2 p, const char* what) {
  if (!std::isfinite(p.x) || !std::isfinite(p.y)) {
    throw InvalidInput(std::string("ClearanceQuery: ") + what + " must be a finite point, got (" +
                       std::to_string(p.x) + ", " + std::to_string(p.y) + ")");
  }
}

void check_cap(double cap) {
  if (std::isnan(cap) || cap < 0.0) {
    throw InvalidInput("ClearanceQuery: cap must be a non-negative distance in m (or +inf), got " + std::to_string(cap));
  }
}

}  // namespace

double point_box_distance(Vec2 p, Vec2 lo, Vec2 hi) noexcept {
  const double dx = std::max({lo.x - p.x, 0.0, p.x - hi.x});
  const double dy = std::max({lo.y - p.y, 0.0, p.y - hi.y});
  return std::sqrt(dx * dx + dy * dy);
}

double segment_box_distance(Vec2 a, Vec2 b, Vec2 lo, Vec2 hi) noexcept {
  // 1. Liang-Barsky: does the segment meet the closed box?
  double t0 = 0.0;
  double t1 = 1.0;
  if (detail::clip_segment_to_box(a, b - a, lo, hi, t0, t1)) return 0.0;
  // 2. Disjoint convex sets: the distance is attained at a vertex of one of them,
  //    i.e. an endpoint to the box or a box corner to the segment.
  double best = std::min(point_box_distance(a, lo, hi), point_box_distance(b, lo, hi));
  best = std::min(best, point_segment_distance(lo, a, b));
  best = std::min(best, point_segment_distance(hi, a, b));
  best = std::min(best, point_segment_distance({lo.x, hi.y}, a, b));
  best = std::min(best, point_segment_distance({hi.x, lo.y}, a, b));
  return best;
}

ClearanceQuery::ClearanceQuery(const GridMap& map, const DistanceField& field, OutsideMap outside)
    : map_(&map), field_(&field), outside_(outside) {
  if (field.values().size() != map.padded_size() || (!map.empty() && field.stride() != map.stride())) {
    throw InvalidInput("ClearanceQuery: the DistanceField does not belong to this " + std::to_string(map.width()) +
                       "x" + std::to_string(map.height()) + " map (compute it with DistanceField::compute(map))");
  }
  res_ = map.resolution();
  lo_ = map.origin();
  hi_ = {lo_.x + map.width() * res_, lo_.y + map.height() * res_};
}

double ClearanceQuery::rect_distance_(Vec2 m) const noexcept { return point_box_distance(m, lo_, hi_); }

double ClearanceQuery::edge_distance_(Vec2 p) const noexcept {
  if (outside_ != OutsideMap::blocked) return kInf;
  if (map_->empty()) return 0.0;
  const double dx = std::min(p.x - lo_.x, hi_.x - p.x);
  const double dy = std::min(p.y - lo_.y, hi_.y - p.y);
  return std::max(0.0, std::min(dx, dy));
}

void ClearanceQuery::bracket_(Vec2 m, double& lo, double& hi, double& free_radius) const noexcept {
  // NB: clearance is 1-Lipschitz: |dist(m) - clearance(c)| <= |m - centre(c)| for
  // any cell c; use the in-map cell nearest to m. Obstacles lie in the map
  // rectangle, so the distance to it is a lower bound too.
  Cell c = map_->world_to_cell(m);
  c.x = std::clamp(c.x, 0, map_->width() - 1);
  c.y = std::clamp(c.y, 0, map_->height() - 1);
  const double dc = field_->clearance(c);
  const double e = distance(m, map_->cell_center(c));
  free_radius = dc - e;
  lo = std::max(free_radius, rect_distance_(m));
  hi = dc + e;
}

double ClearanceQuery::point(Vec2 p, double cap) const {
  check_finite(p, "point");
  check_cap(cap);
  const double target = std::min(cap, edge_distance_(p));
  if (target <= 0.0) return 0.0;
  if (map_->empty() || !field_->has_obstacles()) return target;
  double lo = 0.0;
  double hi = 0.0;
  double fr = 0.0;
  bracket_(p, lo, hi, fr);
  const double eps = margin(p, res_);
  if (lo - eps >= target) return target;
  const Vec2 o = map_->origin();
  const double res = res_;
  double best = kInf;
  scan_ring(
      *map_, p, fr - eps, std::min(target, hi) + eps,
      [&](int x, int y) {
        const Vec2 c0{o.x + x * res, o.y + y * res};
        return point_box_distance(p, c0, {c0.x + res, c0.y + res});
      },
      best);
  return std::min(best, target);
}

double ClearanceQuery::segment(Vec2 a, Vec2 b, double cap) const {
  check_finite(a, "segment start");
  check_finite(b, "segment end");
  check_cap(cap);
  if (a == b) return point(a, cap);
  // NB: the segment lies inside the (convex) rectangle iff both ends do, and the
  // distance to its edge is concave along it, so its minimum is at an end.
  const double target = std::min({cap, edge_distance_(a), edge_distance_(b)});
  if (target <= 0.0) return 0.0;
  if (map_->empty() || !field_->has_obstacles()) return target;

  const Vec2 d = b - a;
  const double len = norm(d);
  const Vec2 o = map_->origin();
  const double res = res_;
  // Pieces [t0, t1]: at most a cell long near the map, longer (half the distance
  // to the map) far from it, so a far-away segment costs O(log) pieces.
  auto for_each_piece = [&](auto&& f) {
    double t = 0.0;
    while (t < 1.0) {
      const double step = std::max(res, 0.5 * rect_distance_(a + d * t));
      double t1 = step >= (1.0 - t) * len ? 1.0 : t + step / len;
      if (!(t1 > t)) t1 = 1.0;
      if (f(t, t1)) return;
      t = t1;
    }
  };

  // 1. Upper bound U on the distance: the best piece-midpoint bound.
  double u = kInf;
  double best_t0 = 0.0;
  double best_t1 = 1.0;
  for_each_piece([&](double t0, double t1) {
    double lo = 0.0;
    double hi = 0.0;
    double fr = 0.0;
    bracket_(a + d * (0.5 * (t0 + t1)), lo, hi, fr);
    if (hi < u) {
      u = hi;
      best_t0 = t0;
      best_t1 = t1;
    }
    return false;
  });
  const double bound = std::min(target, u);

  // 2. Exact search: per piece, the obstacle cells of its annulus; the piece with
  //    the best bound first, so the exact minimum found prunes the rest.
  double best = kInf;
  auto seg_dist = [&](int x, int y) {
    const Vec2 c0{o.x + x * res, o.y + y * res};
    return segment_box_distance(a, b, c0, {c0.x + res, c0.y + res});
  };
  auto scan_piece = [&](double t0, double t1) {
    const Vec2 m = a + d * (0.5 * (t0 + t1));
    const double l = 0.5 * (t1 - t0) * len;
    double lo = 0.0;
    double hi = 0.0;
    double fr = 0.0;
    bracket_(m, lo, hi, fr);
    const double eps = margin(m, res) + 1e-12 * len;
    const double cur = std::min(bound, best);
    if (lo - l - eps > cur) return false;
    return scan_ring(*map_, m, fr - eps, cur + l + eps, seg_dist, best);
  };
  if (!scan_piece(best_t0, best_t1)) {
    for_each_piece([&](double t0, double t1) {
      if (t0 == best_t0 && t1 == best_t1) return false;
      return scan_piece(t0, t1);
    });
  }
  return std::min(best, target);
}

}  // namespace chargenav
