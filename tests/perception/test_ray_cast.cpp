// Ray casting against brute force: the grid cast equals the minimum of the exact
// per-cell slab test over every blocked cell (bit for bit), on hundreds of seeded maps
// and rays (axis-aligned, through cell corners, from cell boundaries, from outside the
// map); fine sampling confirms the slab reference; the circle and box tests; the
// segment traversal's cells.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <set>
#include <utility>
#include <vector>

#include "chargenav/core/random.hpp"
#include "chargenav/perception/ray_cast.hpp"

namespace chargenav {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

GridMap random_grid(Rng& rng, int w, int h, double res, double p, Vec2 origin) {
  GridMap m(w, h, res, origin);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      if (rng.bernoulli(p)) m.set_blocked(Cell{x, y}, true);
  return m;
}

Vec2 cell_lo(const GridMap& m, int x, int y) {
  return {m.origin().x + x * m.resolution(), m.origin().y + y * m.resolution()};
}
Vec2 cell_hi(const GridMap& m, int x, int y) { return cell_lo(m, x + 1, y + 1); }

/// min over every blocked cell's closed square (and, with the outside blocked, the
/// one-cell ring around the map, which the first exit meets) of ray_box().
double brute_cast(const GridMap& m, Vec2 from, Vec2 dir, double max_range, OutsideMap outside) {
  const bool blocked = outside == OutsideMap::blocked;
  if (blocked) {
    const Vec2 lo = cell_lo(m, 0, 0), hi = cell_lo(m, m.width(), m.height());
    if (!(from.x > lo.x && from.x < hi.x && from.y > lo.y && from.y < hi.y)) return 0.0;
  }
  double best = kInf;
  const int r = blocked ? 1 : 0;
  for (int y = -r; y < m.height() + r; ++y)
    for (int x = -r; x < m.width() + r; ++x)
      if (m.blocked(Cell{x, y})) best = std::min(best, ray_box(from, dir, cell_lo(m, x, y), cell_hi(m, x, y)));
  return best <= max_range ? best : kInf;
}

/// True when p lies in (or within eps of) some blocked closed square.
bool in_blocked(const GridMap& m, Vec2 p, double eps) {
  const Cell c = m.world_to_cell(p);
  for (int dy = -1; dy <= 1; ++dy)
    for (int dx = -1; dx <= 1; ++dx) {
      const Cell n{c.x + dx, c.y + dy};
      if (!m.in_bounds(n) || !m.blocked(n)) continue;
      const Vec2 lo = cell_lo(m, n.x, n.y), hi = cell_hi(m, n.x, n.y);
      if (p.x >= lo.x - eps && p.x <= hi.x + eps && p.y >= lo.y - eps && p.y <= hi.y + eps) return true;
    }
  return false;
}

Vec2 unit(double a) { return {std::cos(a), std::sin(a)}; }

/// A random ray start: generic, snapped to a grid line or corner, or off the map.
Vec2 random_start(Rng& rng, const GridMap& m) {
  const double res = m.resolution();
  const double w = m.width() * res, h = m.height() * res;
  Vec2 p{m.origin().x + rng.uniform(-0.2 * w, 1.2 * w), m.origin().y + rng.uniform(-0.2 * h, 1.2 * h)};
  const auto kind = rng.uniform_int(0, 3);
  if (kind == 1 || kind == 3) p.x = m.origin().x + static_cast<double>(rng.uniform_int(-1, m.width() + 1)) * res;
  if (kind == 2 || kind == 3) p.y = m.origin().y + static_cast<double>(rng.uniform_int(-1, m.height() + 1)) * res;
  return p;
}

/// A random direction: generic, axis-aligned or a lattice diagonal (1, 1), (2, 1)...
Vec2 random_dir(Rng& rng) {
  switch (rng.uniform_int(0, 3)) {
    case 0: {
      const Vec2 axes[4] = {{1, 0}, {-1, 0}, {0, 1}, {0, -1}};
      return axes[rng.uniform_int(0, 3)];
    }
    case 1: {
      const double a = static_cast<double>(rng.uniform_int(1, 3)) * (rng.bernoulli(0.5) ? 1 : -1);
      const double b = static_cast<double>(rng.uniform_int(1, 3)) * (rng.bernoulli(0.5) ? 1 : -1);
      const double n = std::hypot(a, b);
      return {a / n, b / n};
    }
    default:
      return unit(rng.uniform(0.0, 2.0 * std::numbers::pi));
  }
}

TEST(RayCast, GridEqualsPerCellSlabMinimumOnRandomMaps) {
  Rng rng(20240601);
  int hits = 0, zeros = 0, misses = 0;
  for (int trial = 0; trial < 400; ++trial) {
    // Dyadic resolutions and integer origins keep lattice corners exact (rays through
    // corners tie exactly); the others exercise rounding.
    const double ress[4] = {1.0, 0.5, 0.25, 0.15};
    const double res = ress[trial % 4];
    const Vec2 origin = trial % 3 == 0 ? Vec2{-2.0, 3.0} : Vec2{rng.uniform(-5, 5), rng.uniform(-5, 5)};
    const GridMap m = random_grid(rng, static_cast<int>(rng.uniform_int(1, 24)), static_cast<int>(rng.uniform_int(1, 24)),
                                  res, rng.uniform(0.0, 0.3), trial % 2 ? origin : Vec2{0.0, 0.0});
    for (int k = 0; k < 30; ++k) {
      // Some rays start at a cell corner or on a grid line and aim along the lattice
      // diagonals (through corners) or the axes (along grid lines).
      const Vec2 from = random_start(rng, m);
      const Vec2 dir = random_dir(rng);
      const double max_range = rng.bernoulli(0.3) ? rng.uniform(0.0, 10.0 * res) : 1e9;
      for (OutsideMap out : {OutsideMap::blocked, OutsideMap::ignored}) {
        const double want = brute_cast(m, from, dir, max_range, out);
        const double got = cast_ray_grid(m, from, dir, max_range, out);
        ASSERT_EQ(got, want) << "trial " << trial << " from (" << from.x << ", " << from.y << ") dir (" << dir.x
                             << ", " << dir.y << ") outside " << static_cast<int>(out) << " map " << m.width() << "x"
                             << m.height() << " res " << res;
        if (want == 0.0) ++zeros;
        else if (want == kInf) ++misses;
        else ++hits;
      }
    }
  }
  // The mix really covers the three outcomes.
  EXPECT_GT(hits, 3000);
  EXPECT_GT(zeros, 500);
  EXPECT_GT(misses, 1000);
}

TEST(RayCast, SlabReferenceAgreesWithFineSampling) {
  Rng rng(7);
  for (int trial = 0; trial < 200; ++trial) {
    const double res = trial % 2 ? 0.05 : 0.3;
    const GridMap m = random_grid(rng, 20, 15, res, 0.15, Vec2{rng.uniform(-1, 1), rng.uniform(-1, 1)});
    const Vec2 from{m.origin().x + rng.uniform(0.0, 20 * res), m.origin().y + rng.uniform(0.0, 15 * res)};
    const Vec2 dir = unit(rng.uniform(0.0, 2.0 * std::numbers::pi));
    const double t = cast_ray_grid(m, from, dir, 1e9, OutsideMap::ignored);
    const double step = res * 1e-3;
    const double limit = std::isfinite(t) ? t : 40 * res;
    // No sample before the hit is in a blocked square...
    for (double s = 0.0; s < limit - 1e-9; s += step) ASSERT_FALSE(in_blocked(m, from + dir * s, 0.0)) << trial << " s " << s;
    // ...and the hit point is on one.
    if (std::isfinite(t)) EXPECT_TRUE(in_blocked(m, from + dir * t, 1e-9)) << trial;
  }
}

TEST(RayCast, KnownCases) {
  GridMap m(10, 10, 1.0);
  m.set_blocked(Cell{5, 5});
  // Straight along +x through the blocked cell's row.
  EXPECT_EQ(cast_ray_grid(m, {0.5, 5.5}, {1, 0}, 100), 4.5);
  // Along the blocked cell's lower edge (y = 5): the closed square is touched.
  EXPECT_EQ(cast_ray_grid(m, {0.5, 5.0}, {1, 0}, 100), 4.5);
  EXPECT_EQ(cast_ray_grid(m, {0.5, 6.0}, {1, 0}, 100), 4.5);
  EXPECT_EQ(cast_ray_grid(m, {0.5, 6.0}, {1, 0}, 100, OutsideMap::ignored), 4.5);
  // Just above its top edge: the map edge at x = 10.
  EXPECT_EQ(cast_ray_grid(m, {0.5, 6.25}, {1, 0}, 100), 9.5);
  EXPECT_EQ(cast_ray_grid(m, {0.5, 6.25}, {1, 0}, 100, OutsideMap::ignored), kInf);
  // Through the corner (5, 5) diagonally from (4, 4): touches the cell's corner.
  const double s = std::numbers::sqrt2 / 2;
  EXPECT_NEAR(cast_ray_grid(m, {3.0, 3.0}, {s, s}, 100), 2.0 * std::numbers::sqrt2, 1e-12);
  // Grazing the corner (6, 5) on the way up-left: from (7, 4) through (6, 5).
  EXPECT_NEAR(cast_ray_grid(m, {7.0, 4.0}, {-s, s}, 100), std::numbers::sqrt2, 1e-12);
  // Starting inside or on the blocked cell returns 0; max_range caps.
  EXPECT_EQ(cast_ray_grid(m, {5.5, 5.5}, {1, 0}, 100), 0.0);
  EXPECT_EQ(cast_ray_grid(m, {6.0, 5.5}, {1, 0}, 100), 0.0);
  EXPECT_EQ(cast_ray_grid(m, {0.5, 5.5}, {1, 0}, 4.4), kInf);
  EXPECT_EQ(cast_ray_grid(m, {0.5, 5.5}, {1, 0}, 4.5), 4.5);
  // Outside the map: 0 when the outside is blocked, else cast from where it enters.
  EXPECT_EQ(cast_ray_grid(m, {-3.0, 5.5}, {1, 0}, 100), 0.0);
  EXPECT_EQ(cast_ray_grid(m, {-3.0, 5.5}, {1, 0}, 100, OutsideMap::ignored), 8.0);
  EXPECT_EQ(cast_ray_grid(m, {-3.0, 5.5}, {-1, 0}, 100, OutsideMap::ignored), kInf);
  // Along the map's top edge from outside: touches the top row only.
  GridMap top(4, 4, 1.0);
  top.set_blocked(Cell{2, 3});
  EXPECT_EQ(cast_ray_grid(top, {-1.0, 4.0}, {1, 0}, 100, OutsideMap::ignored), 3.0);
}

TEST(RayCast, CircleAndBoxAgainstSampling) {
  Rng rng(99);
  for (int k = 0; k < 600; ++k) {
    const Vec2 from{rng.uniform(-3, 3), rng.uniform(-3, 3)};
    const Vec2 dir = k % 10 == 0 ? Vec2{k % 20 ? 1.0 : 0.0, k % 20 ? 0.0 : -1.0} : unit(rng.uniform(0, 2 * std::numbers::pi));
    const Vec2 c{rng.uniform(-3, 3), rng.uniform(-3, 3)};
    const double r = rng.uniform(0.05, 1.0);
    const double tc = ray_circle(from, dir, c, r);
    const double tb = ray_box(from, dir, c - Vec2{r, r}, c + Vec2{r, r});
    const double step = 2e-4;
    double sc = kInf, sb = kInf;
    for (double t = 0.0; t < 12.0 && (sc == kInf || sb == kInf); t += step) {
      const Vec2 p = from + dir * t;
      if (sc == kInf && distance(p, c) <= r) sc = t;
      if (sb == kInf && std::abs(p.x - c.x) <= r && std::abs(p.y - c.y) <= r) sb = t;
    }
    // Sampling finds the first inside sample, at most one step after the exact entry
    // (it can miss a graze shorter than a step: then the exact hit is a near-tangent).
    if (sc != kInf) EXPECT_NEAR(tc, sc, step + 1e-9) << k;
    else if (tc != kInf) EXPECT_LT(std::abs(cross(dir, c - from)) - r, 1e-3) << k;
    if (sb != kInf) EXPECT_NEAR(tb, sb, step + 1e-9) << k;
    if (tc != kInf) EXPECT_NEAR(distance(from + dir * tc, c), tc == 0.0 ? std::min(distance(from, c), r) : r, 1e-9);
  }
  EXPECT_EQ(ray_circle({0, 0}, {1, 0}, {3, 0}, 1), 2.0);
  EXPECT_EQ(ray_circle({0, 1}, {1, 0}, {3, 0}, 1), 3.0);  // tangent
  EXPECT_EQ(ray_circle({3, 0.5}, {1, 0}, {3, 0}, 1), 0.0);  // inside
  EXPECT_EQ(ray_circle({0, 0}, {-1, 0}, {3, 0}, 1), kInf);
  EXPECT_EQ(ray_box({0, 0}, {1, 0}, {2, -1}, {4, 1}), 2.0);
  EXPECT_EQ(ray_box({0, 1}, {1, 0}, {2, -1}, {4, 1}), 2.0);  // along the top edge
  EXPECT_EQ(ray_box({0, 1.5}, {1, 0}, {2, -1}, {4, 1}), kInf);
  EXPECT_EQ(ray_box({3, 0}, {0, 1}, {2, -1}, {4, 1}), 0.0);
}

TEST(RayCast, SegmentCellsAreTheCrossedCellsInOrder) {
  Rng rng(4242);
  std::vector<Cell> cells;
  cells.reserve(256);
  for (int trial = 0; trial < 600; ++trial) {
    const double res = trial % 3 == 0 ? 1.0 : (trial % 3 == 1 ? 0.25 : 0.15);
    const GridMap m(static_cast<int>(rng.uniform_int(1, 20)), static_cast<int>(rng.uniform_int(1, 20)), res,
                    trial % 2 ? Vec2{0.0, 0.0} : Vec2{rng.uniform(-2, 2), rng.uniform(-2, 2)});
    const Vec2 a = random_start(rng, m);
    const Vec2 b = rng.bernoulli(0.5) ? random_start(rng, m) : a + random_dir(rng) * rng.uniform(0.0, 8.0 * res);
    const std::size_t cap = cells.capacity();
    const auto* data = cells.data();
    segment_cells(m, a, b, cells);
    if (cells.size() <= cap) EXPECT_EQ(cells.data(), data) << "reallocated with capacity";
    const double len = distance(a, b);
    const Vec2 dir = len > 0 ? (b - a) / len : Vec2{1, 0};
    std::set<std::pair<int, int>> listed;
    double prev_t = -1.0;
    for (std::size_t i = 0; i < cells.size(); ++i) {
      const Cell c = cells[i];
      ASSERT_TRUE(m.in_bounds(c));
      EXPECT_TRUE(listed.insert({c.x, c.y}).second) << "listed twice";
      if (i > 0) EXPECT_LE(std::max(std::abs(c.x - cells[i - 1].x), std::abs(c.y - cells[i - 1].y)), 1);
      // Each listed cell's closed square meets the segment; entries are in order.
      const double t = len > 0 ? ray_box(a, dir, cell_lo(m, c.x, c.y), cell_hi(m, c.x, c.y)) : 0.0;
      ASSERT_LE(t, len + 1e-12) << "trial " << trial;
      EXPECT_GE(t, prev_t);
      prev_t = t;
    }
    // Every cell whose interior the segment crosses is listed: sample the segment
    // at points clearly inside a cell.
    if (len > 0)
      for (double s = 0.0; s <= len; s += res * 0.01) {
        const Vec2 p = a + dir * s;
        const Cell c = m.world_to_cell(p);
        if (!m.in_bounds(c)) continue;
        const Vec2 lo = cell_lo(m, c.x, c.y), hi = cell_hi(m, c.x, c.y);
        const double e = res * 1e-6;
        if (p.x > lo.x + e && p.x < hi.x - e && p.y > lo.y + e && p.y < hi.y - e)
          ASSERT_TRUE(listed.count({c.x, c.y})) << "trial " << trial << " missed " << c.x << "," << c.y;
      }
    if (m.contains(a) && len > 0 && m.contains(a + dir * 1e-9 * res)) {
      ASSERT_FALSE(cells.empty());
    }
  }
  const GridMap m(10, 10, 1.0);
  segment_cells(m, {0.5, 0.5}, {3.5, 0.5}, cells);
  EXPECT_EQ(cells, (std::vector<Cell>{{0, 0}, {1, 0}, {2, 0}, {3, 0}}));
  segment_cells(m, {0.5, 0.5}, {2.5, 2.5}, cells);  // through corners: diagonal steps
  EXPECT_EQ(cells, (std::vector<Cell>{{0, 0}, {1, 1}, {2, 2}}));
  segment_cells(m, {0.5, 0.5}, {3.0, 0.5}, cells);  // b on a grid line: the cell beyond is not entered
  EXPECT_EQ(cells, (std::vector<Cell>{{0, 0}, {1, 0}, {2, 0}}));
  segment_cells(m, {-5.0, 2.5}, {1.5, 2.5}, cells);  // from outside
  EXPECT_EQ(cells, (std::vector<Cell>{{0, 2}, {1, 2}}));
  segment_cells(m, {4.2, 4.2}, {4.2, 4.2}, cells);
  EXPECT_EQ(cells, (std::vector<Cell>{{4, 4}}));
}

}  // namespace
}  // namespace chargenav
