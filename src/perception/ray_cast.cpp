/// Ray casting (perception/ray_cast.hpp): exact ray-shape tests and the
/// Amanatides-Woo grid traversal they are checked against.
#include "chargenav/perception/ray_cast.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

namespace chargenav {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

/// One axis of the traversal. Grid line k lies at o + k res; its crossing time is
/// (edge(k) - f) * inv, the same expression ray_box() uses for a cell's slab.
struct Axis {
  double o = 0.0, res = 1.0, f = 0.0, d = 0.0, inv = kInf;
  int n = 0;     ///< cells along the axis
  int step = 0;  ///< +1, -1 or 0 (d == 0)

  Axis(double origin, double resolution, double from, double dir, int cells) noexcept
      : o(origin), res(resolution), f(from), d(dir), inv(1.0 / dir), n(cells), step(dir > 0.0 ? 1 : dir < 0.0 ? -1 : 0) {}
  double edge(int k) const noexcept { return o + static_cast<double>(k) * res; }
  double t_edge(int k) const noexcept { return (edge(k) - f) * inv; }
  /// A first guess of the cell holding coordinate p, clamped to [-1, n].
  int guess(double p) const noexcept {
    const double g = std::floor((p - o) / res);
    if (!(g > -1.0)) return -1;  // NB: also NaN
    if (g > static_cast<double>(n)) return n;
    return static_cast<int>(g);
  }
  /// The cell the ray is in just after time t0 (the cell ahead), in [-1, n], and
  /// whether the cell behind it is touched at t0 too (t0 on a grid line).
  /// For d == 0 the cell holding f (largest k with edge(k) <= f); `behind` then means
  /// the ray runs along grid line k for its whole length.
  int start(double t0, bool& behind) const noexcept {
    int k = guess(f + t0 * d);
    if (step > 0) {  // largest k with t_edge(k) <= t0
      while (k < n && t_edge(k + 1) <= t0) ++k;
      while (k > -1 && t_edge(k) > t0) --k;
      behind = k > -1 && t_edge(k) == t0;
    } else if (step < 0) {  // smallest k with t_edge(k + 1) <= t0
      while (k > -1 && t_edge(k) <= t0) --k;
      while (k < n && t_edge(k + 1) > t0) ++k;
      behind = k < n && t_edge(k + 1) == t0;
    } else {  // largest k with edge(k) <= f
      while (k < n && edge(k + 1) <= f) ++k;
      while (k > -1 && edge(k) > f) --k;
      behind = k > -1 && edge(k) == f;
    }
    return k;
  }
  /// Time of the next grid line crossing out of cell k (+inf when d == 0).
  double next(int k) const noexcept {
    if (step > 0) return t_edge(k + 1);
    if (step < 0) return t_edge(k);
    return kInf;
  }
  /// The other cell touched at t0 (see start()): behind the ray, or for d == 0 the
  /// cell on the other side of the grid line.
  int behind_cell(int k) const noexcept { return step < 0 ? k + 1 : k - 1; }
};

/// The grid's cast with the outside blocked (Blocked = true) or ignored.
template <bool Blocked>
double cast(const GridMap& map, Vec2 from, Vec2 dir, double max_range) noexcept {
  const Axis ax(map.origin().x, map.resolution(), from.x, dir.x, map.width());
  const Axis ay(map.origin().y, map.resolution(), from.y, dir.y, map.height());
  const std::uint8_t* occ = map.occupancy();
  const int stride = map.stride();
  const int w = map.width(), h = map.height();
  // NB: every (x, y) passed here is in [-1, w] x [-1, h]: the padded array's border
  // (blocked) covers the cells one step off the map.
  auto hit = [&](int x, int y) noexcept {
    if constexpr (Blocked) {
      return occ[static_cast<std::size_t>((y + 1) * stride + x + 1)] != 0;
    } else {
      return x >= 0 && y >= 0 && x < w && y < h && occ[static_cast<std::size_t>((y + 1) * stride + x + 1)] != 0;
    }
  };
  double t0 = 0.0;
  if constexpr (Blocked) {
    // Outside, or on the edge (the closed outside touches it): a blocked start.
    if (!(from.x > ax.edge(0) && from.x < ax.edge(w) && from.y > ay.edge(0) && from.y < ay.edge(h))) return 0.0;
  } else {
    t0 = ray_box(from, dir, Vec2{ax.edge(0), ay.edge(0)}, Vec2{ax.edge(w), ay.edge(h)});
    if (!(t0 <= max_range)) return kInf;
  }
  bool bx = false, by = false;
  int kx = ax.start(t0, bx), ky = ay.start(t0, by);
  const int ox = ax.behind_cell(kx), oy = ay.behind_cell(ky);
  if (hit(kx, ky) || (bx && hit(ox, ky)) || (by && hit(kx, oy)) || (bx && by && hit(ox, oy))) return t0;
  // A ray along a grid line touches the cells on both sides of it all the way.
  const bool twin_x = ax.step == 0 && bx, twin_y = ay.step == 0 && by;
  auto alive = [&]() noexcept {
    if constexpr (Blocked) {
      return true;  // the border stops the ray first
    } else {
      const bool in_x = kx >= 0 && kx < w, in_y = ky >= 0 && ky < h;
      return (in_x && in_y) || (twin_x && in_y && kx - 1 >= 0 && kx - 1 < w) ||
             (twin_y && in_x && ky - 1 >= 0 && ky - 1 < h);
    }
  };
  if (!alive()) return kInf;
  double tx = ax.next(kx), ty = ay.next(ky);
  for (;;) {
    if (tx < ty) {
      if (tx > max_range) return kInf;
      kx += ax.step;
      if (hit(kx, ky) || (twin_y && hit(kx, ky - 1))) return tx;
      tx = ax.next(kx);
    } else if (ty < tx) {
      if (ty > max_range) return kInf;
      ky += ay.step;
      if (hit(kx, ky) || (twin_x && hit(kx - 1, ky))) return ty;
      ty = ay.next(ky);
    } else {  // an exact corner: the point touches all four cells around it
      if (!(tx <= max_range)) return kInf;
      const double t = tx;
      if (hit(kx + ax.step, ky) || hit(kx, ky + ay.step) || hit(kx + ax.step, ky + ay.step)) return t;
      kx += ax.step;
      ky += ay.step;
      tx = ax.next(kx);
      ty = ay.next(ky);
    }
    if (!alive()) return kInf;
  }
}

}  // namespace

double ray_circle(Vec2 from, Vec2 dir, Vec2 center, double radius) noexcept {
  const Vec2 m = from - center;
  const double c = dot(m, m) - radius * radius;
  if (c <= 0.0) return 0.0;
  const double b = dot(m, dir);
  if (b >= 0.0) return kInf;  // outside and moving away (or tangentially)
  const double disc = b * b - c;
  if (disc < 0.0) return kInf;
  // NB: the smaller root as c / q (q = -b + sqrt(disc) > 0) avoids the cancellation
  // of -b - sqrt(disc) for a far disc.
  const double q = -b + std::sqrt(disc);
  return c / q;
}

double ray_box(Vec2 from, Vec2 dir, Vec2 lo, Vec2 hi) noexcept {
  // The slab method: the ray's parameter interval inside each axis' slab, intersected.
  double t_in = 0.0, t_out = kInf;
  const auto slab = [&](double o, double d, double l, double h) {
    if (d == 0.0) return o >= l && o <= h;  // parallel: inside the slab or never
    // NB: times the inverse, bit for bit the expression of the traversal's t_edge().
    const double inv = 1.0 / d;
    double a = (l - o) * inv, b = (h - o) * inv;
    if (a > b) std::swap(a, b);
    t_in = std::max(t_in, a);
    t_out = std::min(t_out, b);
    return true;
  };
  if (!slab(from.x, dir.x, lo.x, hi.x) || !slab(from.y, dir.y, lo.y, hi.y)) return kInf;
  return t_in <= t_out ? t_in : kInf;
}

double cast_ray_grid(const GridMap& map, Vec2 from, Vec2 dir, double max_range, OutsideMap outside) noexcept {
  if (map.empty()) return outside == OutsideMap::blocked ? 0.0 : kInf;
  return outside == OutsideMap::blocked ? cast<true>(map, from, dir, max_range) : cast<false>(map, from, dir, max_range);
}

void segment_cells(const GridMap& map, Vec2 a, Vec2 b, std::vector<Cell>& out) {
  out.clear();
  if (map.empty()) return;
  const double len = distance(a, b);
  if (!(len > 0.0)) {
    const Cell c = map.world_to_cell(a);
    if (map.in_bounds(c)) out.push_back(c);
    return;
  }
  const Vec2 dir = (b - a) / len;
  const Axis ax(map.origin().x, map.resolution(), a.x, dir.x, map.width());
  const Axis ay(map.origin().y, map.resolution(), a.y, dir.y, map.height());
  const double t0 = ray_box(a, dir, Vec2{ax.edge(0), ay.edge(0)}, Vec2{ax.edge(map.width()), ay.edge(map.height())});
  if (!(t0 <= len)) return;
  bool bx = false, by = false;
  int kx = ax.start(t0, bx), ky = ay.start(t0, by);
  double tx = ax.next(kx), ty = ay.next(ky);
  while (map.in_bounds(Cell{kx, ky})) {
    out.push_back(Cell{kx, ky});
    const double t = std::min(tx, ty);
    if (!(t < len)) break;
    if (tx <= t) {
      kx += ax.step;
      tx = ax.next(kx);
    }
    if (ty <= t) {
      ky += ay.step;
      ty = ay.next(ky);
    }
  }
}

}  // namespace chargenav
