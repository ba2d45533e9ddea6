#include "chargenav/local/clearance_batch.hpp"

#include <algorithm>
#include <cmath>

namespace chargenav::detail {

namespace {
inline double len(double x, double y) noexcept { return std::sqrt(x * x + y * y); }
/// Relative slack of the squared-distance prefilters and of the row bound: far above
/// the round-off of metre-sized values, far below any clearance that matters.
constexpr double kSlack = 1e-9;
}  // namespace

void moving_clearance_batch(const CriticContext& c, const HeadingGroup& g, BatchScratch& s,
                            std::span<double> min_out, std::span<int> first_out) {
  const int count = g.count, n = g.poses;
  const auto cnt = static_cast<std::size_t>(count);
  const std::size_t n_discs = c.footprint.size(), n_moving = c.moving.size();
  const bool single = n_discs == 1 && c.footprint[0].center == Vec2{};
  const StartCache& cache = c.start_cache;
  s.qx.resize(cnt);
  s.qy.resize(cnt);
  s.lo_a.resize(cnt * n_moving);
  s.lo_b.resize(cnt * n_moving);
  s.limit2.resize(cnt * n_moving);
  s.flag_k.resize(cnt * n_moving);
  s.best.assign(cnt, 1e300);
  s.first.assign(cnt, n);
  if (n_moving == 0 || count == 0 || n == 0) {
    std::copy(s.best.begin(), s.best.end(), min_out.begin());
    std::copy(s.first.begin(), s.first.end(), first_out.begin());
    return;
  }
  // C0: the smallest clearance of the shared start pose bounds every rollout's minimum.
  double c0 = 1e300;
  for (double v : cache.moving_clearance) c0 = std::min(c0, v);
  for (double v : cache.static_clearance) c0 = std::min(c0, v);
  const double cap_c0 = std::min(c0, c.clearance_cap_m);
  double max_speed = 0.0;
  for (int m = 0; m < count; ++m) max_speed = std::max(max_speed, g.speed[m]);
  const double dt = g.dt;
  const bool predict = c.predict_moving;

  for (std::size_t j = 0; j < n_discs; ++j) {
    const Circle& d = c.footprint[j];
    const double lever = len(d.center.x, d.center.y);
    // The pose threshold of rollout m (ClearanceCritic::evaluate's, to the last rounding).
    auto disc_threshold = [&](double speed) {
      const double move = (speed + g.abs_wz * lever) * dt;
      return c.safety_margin_m + (c.sweep_margin ? 0.5 * move : 0.0);
    };
    // 1. Per obstacle: accumulators, the prefilter limits, pose 0 from the start cache.
    s.thr.resize(cnt);
    for (int m = 0; m < count; ++m) s.thr[static_cast<std::size_t>(m)] = disc_threshold(g.speed[m]);
    for (std::size_t o = 0; o < n_moving; ++o) {
      const MovingObstacle& ob = c.moving[o];
      const double extra = (predict && c.sweep_margin) ? 0.5 * len(ob.velocity.x, ob.velocity.y) * dt : 0.0;
      const double reach = ob.shape == ObstacleShape::circle ? ob.size + d.radius : d.radius;
      const double v0 = cache.moving_clearance[o * n_discs + j];
      double* la = s.lo_a.data() + o * cnt;
      double* lb = s.lo_b.data() + o * cnt;
      double* l2 = s.limit2.data() + o * cnt;
      double* fk = s.flag_k.data() + o * cnt;
      for (int m = 0; m < count; ++m) {
        const double thr = s.thr[static_cast<std::size_t>(m)] + extra;
        la[m] = 1e300;
        lb[m] = 1e300;
        fk[m] = static_cast<double>(n);
        const double lim = thr + reach + kSlack * (1.0 + thr + reach);
        l2[m] = ob.shape == ObstacleShape::circle ? lim * lim : lim;
        s.best[static_cast<std::size_t>(m)] = std::min(s.best[static_cast<std::size_t>(m)], v0);
        if (v0 < thr) s.first[static_cast<std::size_t>(m)] = 0;
      }
    }
    const double thr_max_disc = disc_threshold(max_speed);
    // 2. Pose rows 1..n-1: the discs' centres, the row's box, then every obstacle.
    for (int k = 1; k < n; ++k) {
      const double* X = g.x + static_cast<std::size_t>(k) * cnt;
      const double* Y = g.y + static_cast<std::size_t>(k) * cnt;
      const double* qx = X;
      const double* qy = Y;
      if (!single) {
        const double cs = g.cos_k[k], sn = g.sin_k[k];
        const double ax = cs * d.center.x, bx = sn * d.center.y, ay = sn * d.center.x, by = cs * d.center.y;
        for (int m = 0; m < count; ++m) {
          s.qx[static_cast<std::size_t>(m)] = X[m] + ax - bx;  // NB: disc_at's order of operations
          s.qy[static_cast<std::size_t>(m)] = Y[m] + ay + by;
        }
        qx = s.qx.data();
        qy = s.qy.data();
      }
      // NB: two lanes of accumulators (GCC vectorises no floating-point min reduction).
      double lo2[2] = {qx[0], qx[0]}, hi2[2] = {qx[0], qx[0]}, lo2y[2] = {qy[0], qy[0]}, hi2y[2] = {qy[0], qy[0]};
      int m2 = 0;
      for (; m2 + 1 < count; m2 += 2)
        for (int l = 0; l < 2; ++l) {
          const double vx = qx[m2 + l], vy = qy[m2 + l];
          lo2[l] = vx < lo2[l] ? vx : lo2[l];
          hi2[l] = hi2[l] < vx ? vx : hi2[l];
          lo2y[l] = vy < lo2y[l] ? vy : lo2y[l];
          hi2y[l] = hi2y[l] < vy ? vy : hi2y[l];
        }
      double bx_lo = std::min(lo2[0], lo2[1]), bx_hi = std::max(hi2[0], hi2[1]);
      double by_lo = std::min(lo2y[0], lo2y[1]), by_hi = std::max(hi2y[0], hi2y[1]);
      if (m2 < count) {
        bx_lo = std::min(bx_lo, qx[m2]);
        bx_hi = std::max(bx_hi, qx[m2]);
        by_lo = std::min(by_lo, qy[m2]);
        by_hi = std::max(by_hi, qy[m2]);
      }
      const double t = dt * k;
      for (std::size_t o = 0; o < n_moving; ++o) {
        const MovingObstacle& ob = c.moving[o];
        const Vec2 oc = predict ? ob.position_at(t) : ob.position;
        const bool circle = ob.shape == ObstacleShape::circle;
        const double half = circle ? 0.0 : ob.size;
        const double extra = (predict && c.sweep_margin) ? 0.5 * len(ob.velocity.x, ob.velocity.y) * dt : 0.0;
        const double reach = circle ? ob.size + d.radius : d.radius;
        // NB: the row's box vs the obstacle (a point or a square): below every clearance of the row.
        const double gx = std::max({0.0, bx_lo - (oc.x + half), (oc.x - half) - bx_hi});
        const double gy = std::max({0.0, by_lo - (oc.y + half), (oc.y - half) - by_hi});
        const double row_lb = len(gx, gy) - reach;
        if (row_lb - kSlack * (1.0 + std::abs(row_lb)) > std::max(cap_c0, thr_max_disc + extra)) continue;
        double* la = s.lo_a.data() + o * cnt;
        double* lb = s.lo_b.data() + o * cnt;
        double* fk = s.flag_k.data() + o * cnt;
        const double* l2 = s.limit2.data() + o * cnt;
        const double kd = static_cast<double>(k);
        // NB: branch-free (ternaries, no reduction) so that GCC vectorises them; fk[m]
        // is the first pose whose prefilter fired (rows come in increasing k).
        if (circle) {
          const double ox = oc.x, oy = oc.y;
          for (int m = 0; m < count; ++m) {
            const double dx = qx[m] - ox, dy = qy[m] - oy;
            const double d2 = dx * dx + dy * dy;
            const double a = la[m], f = fk[m];
            la[m] = d2 < a ? d2 : a;
            fk[m] = ((d2 < l2[m]) & (kd < f)) ? kd : f;
          }
        } else {
          const double size = ob.size, ox = oc.x, oy = oc.y;
          for (int m = 0; m < count; ++m) {  // NB: two loops: GCC 12 vectorises each, not both in one
            const double ex = std::abs(qx[m] - ox) - size, ey = std::abs(qy[m] - oy) - size;
            const double mx = ex < ey ? ey : ex;  // std::max(ex, ey)
            const double a = la[m], f = fk[m];
            la[m] = mx < a ? mx : a;
            fk[m] = ((mx < l2[m]) & (kd < f)) ? kd : f;
          }
          for (int m = 0; m < count; ++m) {
            const double ex = std::abs(qx[m] - ox) - size, ey = std::abs(qy[m] - oy) - size;
            // NB: max(e, 0) exactly (doubling and halving are exact), without a branch.
            const double ux = 0.5 * (ex + std::abs(ex)), uy = 0.5 * (ey + std::abs(ey));
            const double u2 = ux * ux + uy * uy, b = lb[m];
            lb[m] = u2 < b ? u2 : b;
          }
        }
      }
    }
    // 3. Rare: a pose whose prefilter fired; the exact clearance (ClearanceCritic's
    //    formula) decides, from that pose on, until one is unsafe.
    for (std::size_t o = 0; o < n_moving; ++o) {
      const MovingObstacle& ob = c.moving[o];
      const bool circle = ob.shape == ObstacleShape::circle;
      const double extra = (predict && c.sweep_margin) ? 0.5 * len(ob.velocity.x, ob.velocity.y) * dt : 0.0;
      const double reach = circle ? ob.size + d.radius : d.radius;
      const double* fk = s.flag_k.data() + o * cnt;
      for (int m = 0; m < count; ++m) {
        int& f = s.first[static_cast<std::size_t>(m)];
        if (!(fk[m] < static_cast<double>(f))) continue;  // nothing fired before the known first unsafe pose
        const double thr = s.thr[static_cast<std::size_t>(m)] + extra;
        for (int k = static_cast<int>(fk[m]); k < f; ++k) {
          const std::size_t at = static_cast<std::size_t>(k) * cnt + static_cast<std::size_t>(m);
          Vec2 q{g.x[at], g.y[at]};
          if (!single)
            q = {q.x + g.cos_k[k] * d.center.x - g.sin_k[k] * d.center.y, q.y + g.sin_k[k] * d.center.x + g.cos_k[k] * d.center.y};
          const Vec2 oc = predict ? ob.position_at(dt * k) : ob.position;
          const double ax = std::abs(q.x - oc.x), ay = std::abs(q.y - oc.y);
          double cl;
          if (circle) {
            cl = std::sqrt(ax * ax + ay * ay) - reach;
          } else {
            const double ex = ax - ob.size, ey = ay - ob.size;
            if (ex <= 0.0 && ey <= 0.0) {
              cl = std::max(ex, ey) - reach;
            } else {
              const double ux = std::max(ex, 0.0), uy = std::max(ey, 0.0);
              cl = std::sqrt(ux * ux + uy * uy) - reach;
            }
          }
          if (cl < thr) {
            f = k;
            break;
          }
        }
      }
    }
    // 4. Each obstacle's smallest clearance per rollout: sqrt and reach are monotone, so
    //    the smallest squared distance gives it exactly (squares: inside first).
    for (std::size_t o = 0; o < n_moving; ++o) {
      const MovingObstacle& ob = c.moving[o];
      const double* la = s.lo_a.data() + o * cnt;
      const double* lb = s.lo_b.data() + o * cnt;
      const bool circle = ob.shape == ObstacleShape::circle;
      const double reach = circle ? ob.size + d.radius : d.radius;
      for (int m = 0; m < count; ++m) {
        if (la[m] >= 1e300) continue;  // every row skipped
        const double v = circle ? std::sqrt(la[m]) - reach : la[m] <= 0.0 ? la[m] - reach : std::sqrt(lb[m]) - reach;
        double& b = s.best[static_cast<std::size_t>(m)];
        b = std::min(b, v);
      }
    }
  }
  std::copy(s.best.begin(), s.best.end(), min_out.begin());
  std::copy(s.first.begin(), s.first.end(), first_out.begin());
}

}  // namespace chargenav::detail
