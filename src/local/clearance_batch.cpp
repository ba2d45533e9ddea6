#include "chargenav/local/clearance_batch.hpp"

#include <algorithm>
#include <cmath>

namespace chargenav::detail {

namespace {
inline double len(double x, double y) noexcept { return std::sqrt(x * x + y * y); }
/// Relative slack of the box bounds: far above the round-off of metre-sized values,
/// far below any clearance that matters.
constexpr double kSlack = 1e-9;
constexpr int kTile = kBatchTile;

// The tile kernels: the smallest key per member. NB: a fixed trip count, restrict
// pointers and ternaries (no branch, no floating-point reduction) so that GCC
// vectorises them (SSE2 minpd).

/// A disc obstacle at (ox, oy): la = the smallest squared centre distance.
inline void circle_tile(const double* __restrict qx, const double* __restrict qy, double ox, double oy,
                        double* __restrict la) noexcept {
  for (int m = 0; m < kTile; ++m) {
    const double dx = qx[m] - ox, dy = qy[m] - oy;
    const double d2 = dx * dx + dy * dy, a = la[m];
    la[m] = d2 < a ? d2 : a;
  }
}

/// A square obstacle of half side `size` at (ox, oy): la = the smallest key, where the
/// key of a pose is max(ex, ey) inside the square (<= 0) and |max(e, 0)|^2 outside;
/// the clearance is a non-decreasing function of the key (step 4).
inline void square_tile(const double* __restrict qx, const double* __restrict qy, double ox, double oy,
                        double size, double* __restrict la) noexcept {
  for (int m = 0; m < kTile; ++m) {
    const double ex = std::abs(qx[m] - ox) - size, ey = std::abs(qy[m] - oy) - size;
    const double mx = ex < ey ? ey : ex;  // std::max(ex, ey)
    // NB: max(e, 0) exactly (doubling and halving are exact), without a branch.
    const double ux = 0.5 * (ex + std::abs(ex)), uy = 0.5 * (ey + std::abs(ey));
    // NB: inside, u2 = 0 and min(mx, 0) = mx; outside, min(mx, 0) = 0: the key, exactly.
    const double key = 0.5 * (mx - std::abs(mx)) + (ux * ux + uy * uy);
    const double a = la[m];
    la[m] = key < a ? key : a;
  }
}

/// Each tile's twist ranges (vx dt, vy dt) and from them its box at every pose row
/// k = 1..n-1 for every footprint disc, into s.box [((j * n + k) * tiles + t) * 4]:
/// x_k = x_0 + vxdt C_k - vydt S_k, y_k = y_0 + vxdt S_k + vydt C_k with C_k, S_k the
/// sums of the rotations, linear in the twist, so extreme at the range's corners; the
/// box is widened far beyond the recurrence's round-off.
void fill_tile_boxes(const CriticContext& c, const HeadingGroup& g, BatchScratch& s) {
  const int n = g.poses;
  const auto tiles = static_cast<std::size_t>(g.stride / kTile);
  const std::size_t n_discs = c.footprint.size();
  s.tile_v.resize(4 * tiles);
  s.box.resize(n_discs * static_cast<std::size_t>(n) * tiles * 4);
  double ab_max = 0.0;
  for (std::size_t t = 0; t < tiles; ++t) {
    double* v = s.tile_v.data() + 4 * t;
    v[0] = v[1] = g.vxdt[t * kTile];
    v[2] = v[3] = g.vydt[t * kTile];
    for (std::size_t m = t * kTile; m < (t + 1) * kTile; ++m) {
      v[0] = std::min(v[0], g.vxdt[m]);
      v[1] = std::max(v[1], g.vxdt[m]);
      v[2] = std::min(v[2], g.vydt[m]);
      v[3] = std::max(v[3], g.vydt[m]);
    }
    ab_max = std::max(ab_max, std::max(std::abs(v[0]), std::abs(v[1])) + std::max(std::abs(v[2]), std::abs(v[3])));
  }
  const double x0 = g.x[0], y0 = g.y[0];  // NB: every rollout starts there
  const bool single = n_discs == 1 && c.footprint[0].center == Vec2{};
  for (std::size_t j = 0; j < n_discs; ++j) {
    const Circle& d = c.footprint[j];
    double ck = 0.0, sk = 0.0;
    for (int k = 1; k < n; ++k) {
      const auto ku = static_cast<std::size_t>(k);
      ck += g.rot_c[ku];
      sk += g.rot_s[ku];
      double off_x = 0.0, off_y = 0.0;
      if (!single) {
        const double cs = g.cos_k[ku], sn = g.sin_k[ku];
        off_x = cs * d.center.x - sn * d.center.y;
        off_y = sn * d.center.x + cs * d.center.y;
      }
      const double widen = kSlack * (1.0 + std::abs(x0) + std::abs(y0) + std::abs(off_x) + std::abs(off_y) + k * ab_max);
      for (std::size_t t = 0; t < tiles; ++t) {
        const double* v = s.tile_v.data() + 4 * t;
        double* bx = s.box.data() + ((j * static_cast<std::size_t>(n) + ku) * tiles + t) * 4;
        const double xa0 = v[0] * ck, xa1 = v[1] * ck, xb0 = -(v[2] * sk), xb1 = -(v[3] * sk);
        const double ya0 = v[0] * sk, ya1 = v[1] * sk, yb0 = v[2] * ck, yb1 = v[3] * ck;
        bx[0] = x0 + off_x + std::min(xa0, xa1) + std::min(xb0, xb1) - widen;
        bx[1] = x0 + off_x + std::max(xa0, xa1) + std::max(xb0, xb1) + widen;
        bx[2] = y0 + off_y + std::min(ya0, ya1) + std::min(yb0, yb1) - widen;
        bx[3] = y0 + off_y + std::max(ya0, ya1) + std::max(yb0, yb1) + widen;
      }
    }
  }
}

/// One footprint disc's pass of moving_clearance_batch: what its three steps share.
struct DiscPass {
  const CriticContext& c;
  const HeadingGroup& g;
  BatchScratch& s;
  const Circle& d;
  std::size_t j;  ///< the disc's index
  int n;          ///< poses per rollout
  std::size_t cnt, str, tiles;
  bool single;
  double cap_c0;
  double lever;            ///< |d.center|
  double group_thr = 0.0;  ///< the group's largest pose threshold (disc_thresholds)
  /// The pose threshold of a rollout of this speed (ClearanceCritic::evaluate's, to the last rounding).
  double threshold(double speed) const noexcept {
    const double move = (speed + g.abs_wz * lever) * g.dt;
    return c.safety_margin_m + (c.sweep_margin ? 0.5 * move : 0.0);
  }
};

/// moving_clearance_batch's step 1 for one disc.
void disc_thresholds(DiscPass& p) {
  const CriticContext& c = p.c;
  const HeadingGroup& g = p.g;
  BatchScratch& s = p.s;
  const Circle& d = p.d;
  const StartCache& cache = c.start_cache;
  const std::size_t j = p.j, cnt = p.cnt, str = p.str, tiles = p.tiles, n_moving = c.moving.size(),
                    n_discs = c.footprint.size();
  const int n = p.n;
  const bool predict = c.predict_moving;
  const double dt = g.dt;
  // 1. Per member its threshold, per tile the largest; per obstacle its constants,
  //    the accumulators and pose 0 from the start cache.
  for (std::size_t m = 0; m < str; ++m) s.thr[m] = p.threshold(g.speed[m]);
  for (std::size_t t = 0; t < tiles; ++t) {
    double v = 0.0;
    for (std::size_t m = t * kTile; m < (t + 1) * kTile; ++m) v = std::max(v, g.speed[m]);
    s.tile_thr[t] = p.threshold(v);
    p.group_thr = t == 0 ? s.tile_thr[t] : std::max(p.group_thr, s.tile_thr[t]);
  }
  s.fire.assign(n_moving * tiles, n);
  s.touched.assign(n_moving * tiles, 0);  // NB: a tile's accumulators are set on its first row
  for (std::size_t o = 0; o < n_moving; ++o) {
    const MovingObstacle& mo = c.moving[o];
    BatchObstacle& ob = s.ob[o];
    ob.circle = mo.shape == ObstacleShape::circle;
    ob.half = ob.circle ? 0.0 : mo.size;
    ob.reach = ob.circle ? mo.size + d.radius : d.radius;
    ob.extra = (predict && c.sweep_margin) ? 0.5 * len(mo.velocity.x, mo.velocity.y) * dt : 0.0;
    // NB: s.best starts at the smallest pose-0 clearance; the thresholds are monotone
    // in the speed (to the last rounding), so group_thr bounds each member's.
    const double v0 = cache.moving_clearance[o * n_discs + j];
    if (v0 < p.group_thr + ob.extra)
      for (std::size_t m = 0; m < cnt; ++m)
        if (v0 < s.thr[m] + ob.extra) s.first[m] = 0;
  }
}

/// moving_clearance_batch's step 2 for one disc.
void disc_rows(const DiscPass& p) {
  const CriticContext& c = p.c;
  const HeadingGroup& g = p.g;
  BatchScratch& s = p.s;
  const Circle& d = p.d;
  const std::size_t j = p.j, str = p.str, tiles = p.tiles, n_moving = c.moving.size();
  const int n = p.n;
  const bool single = p.single, predict = c.predict_moving;
  const double dt = g.dt, cap_c0 = p.cap_c0, group_thr = p.group_thr;
  // 2. Pose rows 1..n-1: the discs' centres; each obstacle against the group's box,
  //    and, when it can reach that, against each tile's (fill_tile_boxes).
  for (int k = 1; k < n; ++k) {
    const auto ku = static_cast<std::size_t>(k);
    const double* qx = g.x + ku * str;
    const double* qy = g.y + ku * str;
    if (!single) {
      const double cs = g.cos_k[ku], sn = g.sin_k[ku];
      const double ax = cs * d.center.x, bx = sn * d.center.y, ay = sn * d.center.x, by = cs * d.center.y;
      for (std::size_t m = 0; m < str; ++m) {
        s.qx[m] = qx[m] + ax - bx;  // NB: disc_at's order of operations
        s.qy[m] = qy[m] + ay + by;
      }
      qx = s.qx.data();
      qy = s.qy.data();
    }
    const double* boxes = s.box.data() + ((j * static_cast<std::size_t>(n) + ku) * tiles) * 4;
    double gb[4] = {1e300, -1e300, 1e300, -1e300};
    for (std::size_t t = 0; t < tiles; ++t) {
      const double* bx = boxes + 4 * t;
      gb[0] = std::min(gb[0], bx[0]);
      gb[1] = std::max(gb[1], bx[1]);
      gb[2] = std::min(gb[2], bx[2]);
      gb[3] = std::max(gb[3], bx[3]);
    }
    const double t_k = dt * k;
    for (std::size_t o = 0; o < n_moving; ++o) {
      BatchObstacle& ob = s.ob[o];
      const MovingObstacle& mo = c.moving[o];
      const Vec2 oc = predict ? mo.position_at(t_k) : mo.position;
      ob.x = oc.x;
      ob.y = oc.y;
      // NB: a box vs the obstacle (a point or a square): below every clearance in the box.
      auto box_lb = [&](const double* bx) {
        const double gx = std::max({0.0, bx[0] - (oc.x + ob.half), (oc.x - ob.half) - bx[1]});
        const double gy = std::max({0.0, bx[2] - (oc.y + ob.half), (oc.y - ob.half) - bx[3]});
        const double lb = len(gx, gy) - ob.reach;
        return lb - kSlack * (1.0 + std::abs(lb));
      };
      if (box_lb(gb) > std::max(cap_c0, group_thr + ob.extra)) continue;
      for (std::size_t t = 0; t < tiles; ++t) {
        const double lb = box_lb(boxes + 4 * t), thr = s.tile_thr[t] + ob.extra;
        if (lb > std::max(cap_c0, thr)) continue;
        int& fire = s.fire[o * tiles + t];
        if (lb <= thr && fire == n) fire = k;  // NB: no pose of the tile is unsafe before
        const std::size_t m0 = t * kTile;
        double* la = s.lo_a.data() + o * str + m0;
        if (!s.touched[o * tiles + t]) {
          std::fill(la, la + kTile, 1e300);
          s.touched[o * tiles + t] = 1;
        }
        if (ob.circle)
          circle_tile(qx + m0, qy + m0, oc.x, oc.y, la);
        else
          square_tile(qx + m0, qy + m0, oc.x, oc.y, ob.half, la);
      }
    }
  }
}

/// moving_clearance_batch's step 3 for one disc.
void disc_minima(const DiscPass& p) {
  const CriticContext& c = p.c;
  const HeadingGroup& g = p.g;
  BatchScratch& s = p.s;
  const Circle& d = p.d;
  const std::size_t cnt = p.cnt, str = p.str, tiles = p.tiles, n_moving = c.moving.size();
  const bool single = p.single, predict = c.predict_moving;
  const double dt = g.dt;
  // 3. Each obstacle's smallest clearance per rollout: sqrt and reach are monotone, so
  //    the smallest key gives it exactly (squares: inside first), the same value as
  //    ClearanceCritic's formula at that pose. Below the threshold (rare), a pose is
  //    unsafe: the exact clearance finds the first, from the first row where the
  //    tile's box came within the tile's threshold (none is unsafe before; skipped
  //    rows hold no unsafe pose).
  for (std::size_t o = 0; o < n_moving; ++o) {
    const BatchObstacle& ob = s.ob[o];
    const MovingObstacle& mo = c.moving[o];
    const double* la = s.lo_a.data() + o * str;
    for (std::size_t m = 0; m < cnt; ++m) {
      if (!s.touched[o * tiles + m / kTile]) {
        m += kTile - 1;  // NB: every row of the tile skipped (m is its first member)
        continue;
      }
      const double a = la[m];
      if (a >= 1e300) continue;  // every row skipped
      const double v = !ob.circle && a <= 0.0 ? a - ob.reach : std::sqrt(a) - ob.reach;
      s.best[m] = std::min(s.best[m], v);
      const double thr = s.thr[m] + ob.extra;
      if (!(v < thr)) continue;
      int& f = s.first[m];
      for (int k = s.fire[o * tiles + m / kTile]; k < f; ++k) {
        const std::size_t at = static_cast<std::size_t>(k) * str + m;
        Vec2 q{g.x[at], g.y[at]};
        if (!single)
          q = {q.x + g.cos_k[k] * d.center.x - g.sin_k[k] * d.center.y, q.y + g.sin_k[k] * d.center.x + g.cos_k[k] * d.center.y};
        const Vec2 oc = predict ? mo.position_at(dt * k) : mo.position;
        const double ax = std::abs(q.x - oc.x), ay = std::abs(q.y - oc.y);
        double cl;
        if (ob.circle) {
          cl = std::sqrt(ax * ax + ay * ay) - ob.reach;
        } else {
          const double ex = ax - mo.size, ey = ay - mo.size;
          if (ex <= 0.0 && ey <= 0.0) {
            cl = std::max(ex, ey) - ob.reach;
          } else {
            const double ux = std::max(ex, 0.0), uy = std::max(ey, 0.0);
            cl = std::sqrt(ux * ux + uy * uy) - ob.reach;
          }
        }
        if (cl < thr) {
          f = k;
          break;
        }
      }
    }
  }
}

}  // namespace

void moving_clearance_batch(const CriticContext& c, const HeadingGroup& g, BatchScratch& s,
                            std::span<double> min_out, std::span<int> first_out) {
  const int count = g.count, n = g.poses, n_tiles = g.stride / kTile;
  const auto cnt = static_cast<std::size_t>(count);
  const auto str = static_cast<std::size_t>(g.stride);
  const auto tiles = static_cast<std::size_t>(n_tiles);
  const std::size_t n_discs = c.footprint.size(), n_moving = c.moving.size();
  const bool single = n_discs == 1 && c.footprint[0].center == Vec2{};
  const StartCache& cache = c.start_cache;
  s.first.assign(cnt, n);
  if (n_moving == 0 || count == 0 || n == 0) {
    s.best.assign(cnt, 1e300);
    std::copy(s.best.begin(), s.best.end(), min_out.begin());
    std::copy(s.first.begin(), s.first.end(), first_out.begin());
    return;
  }
  s.qx.resize(str);
  s.qy.resize(str);
  s.thr.resize(str);
  s.lo_a.resize(str * n_moving);
  s.tile_thr.resize(tiles);
  s.ob.resize(n_moving);
  fill_tile_boxes(c, g, s);
  // C0: the smallest clearance of the shared start pose bounds every rollout's minimum.
  double c0 = 1e300;
  for (double v : cache.moving_clearance) c0 = std::min(c0, v);
  s.best.assign(cnt, c0);  // NB: pose 0's moving-obstacle clearances, every rollout's
  for (double v : cache.static_clearance) c0 = std::min(c0, v);
  const double cap_c0 = std::min(c0, c.clearance_cap_m);
  for (std::size_t j = 0; j < n_discs; ++j) {
    const Circle& d = c.footprint[j];
    DiscPass p{c, g, s, d, j, n, cnt, str, tiles, single, cap_c0, len(d.center.x, d.center.y)};
    disc_thresholds(p);
    disc_rows(p);
    disc_minima(p);
  }
  std::copy(s.best.begin(), s.best.end(), min_out.begin());
  std::copy(s.first.begin(), s.first.end(), first_out.begin());
}

void static_clearance_batch(const CriticContext& c, const HeadingGroup& g, std::span<const double> max_step2,
                            double max_turn, std::span<double> min_io, std::span<int> first_io) {
  if (c.static_clearance.empty() || g.count == 0 || g.poses == 0) return;
  const int n = g.poses;
  const auto str = static_cast<std::size_t>(g.stride);
  const std::size_t n_discs = c.footprint.size();
  const bool single = n_discs == 1 && c.footprint[0].center == Vec2{};
  const double cap = c.clearance_cap_m, slack = c.static_clearance.lipschitz_slack();
  for (std::size_t j = 0; j < n_discs; ++j) {
    const Circle& d = c.footprint[j];
    const double lever = len(d.center.x, d.center.y);
    const double at0 = c.start_cache.static_clearance[j];
    for (std::size_t m = 0; m < static_cast<std::size_t>(g.count); ++m) {
      // NB: ClearanceCritic::evaluate's threshold and step, to the last rounding.
      const double move = (g.speed[m] + g.abs_wz * lever) * g.dt;
      const double thr = c.safety_margin_m + (c.sweep_margin ? 0.5 * move : 0.0);
      const double step = std::sqrt(max_step2[m]) + max_turn * lever;
      const double inv_step = step > 0.0 ? 1.0 / step : 0.0;
      double min_cl = min_io[m];
      int first = first_io[m];
      // Lipschitz skipping: bound(q') >= bound(q) - |q - q'| - slack, so after a pose
      // whose clearance exceeds the limit + slack by `gap`, the next floor(gap / step)
      // poses cannot fall below the limit (which only decreases).
      int k = 0;
      while (k < n) {
        double cl = at0;
        if (k > 0) {
          const std::size_t at = static_cast<std::size_t>(k) * str + m;
          Vec2 q{g.x[at], g.y[at]};
          if (!single)
            q = {q.x + g.cos_k[k] * d.center.x - g.sin_k[k] * d.center.y, q.y + g.sin_k[k] * d.center.x + g.cos_k[k] * d.center.y};
          cl = c.static_clearance.lower_bound(q) - d.radius;
        }
        min_cl = std::min(min_cl, cl);
        if (cl < thr) first = std::min(first, k);
        const double gap = cl - std::max(std::min(min_cl, cap), thr) - slack;
        if (gap <= 0.0) {
          ++k;
        } else if (step <= 0.0) {
          break;  // the disc does not move
        } else {
          k += 1 + static_cast<int>(std::min(gap * inv_step, static_cast<double>(n)));
        }
      }
      min_io[m] = min_cl;
      first_io[m] = first;
    }
  }
}

}  // namespace chargenav::detail
