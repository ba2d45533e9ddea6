#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <numeric>
#include <string>
#include <vector>

#include "chargenav/core/error.hpp"
#include "chargenav/core/random.hpp"
#include "chargenav/grid/clearance.hpp"
#include "chargenav/perception/clustering.hpp"

namespace chargenav {
namespace {

std::vector<ScanPoint> as_points(const std::vector<Vec2>& v) {
  std::vector<ScanPoint> out;
  for (std::size_t i = 0; i < v.size(); ++i) out.push_back({v[i], i});
  return out;
}

TEST(Clustering, SplitsAtGapsAndMeasuresClusters) {
  // Two objects and a lone return, each point 0.1 m from the previous within a group.
  const auto pts = as_points({{1.0, 0.0}, {1.0, 0.1}, {1.0, 0.2},  // object A
                              {3.0, 0.0},                          // lone return
                              {2.0, 2.0}, {2.1, 2.0}});            // object B
  std::vector<Detection> out{Detection{}};  // cleared first
  cluster_returns(pts, ClusterOptions{}, 4.5, out);
  ASSERT_EQ(out.size(), 2u);
  EXPECT_NEAR(out[0].position.x, 1.0, 1e-12);
  EXPECT_NEAR(out[0].position.y, 0.1, 1e-12);
  EXPECT_NEAR(out[0].radius, 0.1, 1e-12);
  EXPECT_EQ(out[0].points, 3);
  EXPECT_EQ(out[0].stamp, 4.5);
  EXPECT_NEAR(out[1].position.x, 2.05, 1e-12);
  EXPECT_NEAR(out[1].radius, 0.05, 1e-12);
  // min_points 1 keeps the lone return, with radius 0.
  ClusterOptions one;
  one.min_points = 1;
  cluster_returns(pts, one, 0.0, out);
  ASSERT_EQ(out.size(), 3u);
  EXPECT_EQ(out[1].points, 1);
  EXPECT_EQ(out[1].radius, 0.0);
}

TEST(Clustering, DropsWallsByRadius) {
  std::vector<Vec2> wall;
  for (int i = 0; i <= 40; ++i) wall.push_back({0.1 * i, 5.0});  // 4 m long, gaps 0.1 m
  std::vector<Detection> out;
  cluster_returns(as_points(wall), ClusterOptions{}, 0.0, out);
  EXPECT_TRUE(out.empty());
  ClusterOptions big;
  big.max_radius_m = 2.5;
  cluster_returns(as_points(wall), big, 0.0, out);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_NEAR(out[0].radius, 2.0, 1e-9);
}

TEST(Clustering, JoinsAcrossTheWrapOfAFullTurn) {
  // An object behind the robot is seen by the last and the first beams of a 360-degree scan.
  const auto pts = as_points({{-1.0, 0.0}, {-1.0, -0.1}, {0.0, -2.0}, {0.1, -2.0}, {-1.0, 0.2}, {-1.0, 0.1}});
  std::vector<Detection> out;
  cluster_returns(pts, ClusterOptions{}, 0.0, out, /*wraps=*/true);
  ASSERT_EQ(out.size(), 2u);
  EXPECT_EQ(out[0].points, 4);  // the joined one comes first
  EXPECT_NEAR(out[0].position.y, 0.05, 1e-12);
  EXPECT_EQ(out[1].points, 2);
  cluster_returns(pts, ClusterOptions{}, 0.0, out, /*wraps=*/false);
  ASSERT_EQ(out.size(), 3u);
  EXPECT_EQ(out[0].points, 2);
  EXPECT_EQ(out[2].points, 2);
}

TEST(Clustering, ScanWrapsOnlyForAFullTurn) {
  LaserScan s;
  s.ranges.assign(720, 1.0);
  s.angle_increment = 2.0 * std::numbers::pi / 720.0;
  EXPECT_TRUE(scan_wraps(s));
  s.angle_increment = -s.angle_increment;
  EXPECT_TRUE(scan_wraps(s));
  s.ranges.assign(540, 1.0);  // 270 degrees
  EXPECT_FALSE(scan_wraps(s));
  s.ranges.clear();
  EXPECT_FALSE(scan_wraps(s));
}

/// Reference clustering: union-find over the linked consecutive pairs.
std::vector<Detection> reference_clusters(const std::vector<ScanPoint>& p, const ClusterOptions& opt, bool wraps) {
  const std::size_t n = p.size();
  std::vector<std::size_t> parent(n);
  std::iota(parent.begin(), parent.end(), std::size_t{0});
  auto find = [&](std::size_t a) {
    while (parent[a] != a) a = parent[a];
    return a;
  };
  auto link = [&](std::size_t a, std::size_t b) {
    if (distance(p[a].point, p[b].point) <= opt.max_gap_m) parent[find(a)] = find(b);
  };
  for (std::size_t i = 1; i < n; ++i) link(i - 1, i);
  if (wraps && n > 1) link(n - 1, 0);
  std::vector<Detection> out;
  for (std::size_t r = 0; r < n; ++r) {
    if (find(r) != r) continue;
    Vec2 sum{};
    int k = 0;
    for (std::size_t i = 0; i < n; ++i)
      if (find(i) == r) {
        sum += p[i].point;
        ++k;
      }
    const Vec2 c = sum / k;
    double rad = 0.0;
    for (std::size_t i = 0; i < n; ++i)
      if (find(i) == r) rad = std::max(rad, distance(p[i].point, c));
    if (k >= opt.min_points && rad <= opt.max_radius_m) out.push_back({c, rad, k, 0.0});
  }
  return out;
}

TEST(Clustering, EqualsUnionFindReferenceOnRandomWalks) {
  Rng rng(99);
  std::vector<Detection> got;
  for (int trial = 0; trial < 400; ++trial) {
    const int n = static_cast<int>(rng.uniform_int(0, 30));
    std::vector<ScanPoint> pts;
    Vec2 q{rng.uniform(-3, 3), rng.uniform(-3, 3)};
    for (int i = 0; i < n; ++i) {
      // Mostly small steps, sometimes a jump (a new object), sometimes back near the start.
      const double u = rng.uniform();
      if (u < 0.2)
        q = {rng.uniform(-3, 3), rng.uniform(-3, 3)};
      else if (u < 0.25 && !pts.empty())
        q = pts[0].point + Vec2{rng.uniform(-0.2, 0.2), rng.uniform(-0.2, 0.2)};
      else
        q += Vec2{rng.uniform(-0.3, 0.3), rng.uniform(-0.3, 0.3)};
      pts.push_back({q, static_cast<std::size_t>(i)});
    }
    ClusterOptions opt;
    opt.min_points = static_cast<int>(rng.uniform_int(1, 3));
    opt.max_radius_m = rng.uniform(0.2, 2.0);
    const bool wraps = rng.bernoulli(0.5);
    cluster_returns(pts, opt, 0.0, got, wraps);
    auto want = reference_clusters(pts, opt, wraps);
    auto key = [](const Detection& a, const Detection& b) {
      return a.position.x != b.position.x ? a.position.x < b.position.x : a.position.y < b.position.y;
    };
    std::sort(want.begin(), want.end(), key);
    std::vector<Detection> g = got;
    std::sort(g.begin(), g.end(), key);
    ASSERT_EQ(g.size(), want.size()) << "trial " << trial;
    for (std::size_t i = 0; i < g.size(); ++i) {
      EXPECT_NEAR(g[i].position.x, want[i].position.x, 1e-9);
      EXPECT_NEAR(g[i].position.y, want[i].position.y, 1e-9);
      EXPECT_NEAR(g[i].radius, want[i].radius, 1e-9);
      EXPECT_EQ(g[i].points, want[i].points);
    }
  }
}

TEST(Clustering, OptionsNameTheField) {
  auto message = [](const ClusterOptions& o) {
    try {
      o.validate();
    } catch (const InvalidInput& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_EQ(message(ClusterOptions{}), "");
  ClusterOptions o;
  o.min_points = 0;
  EXPECT_NE(message(o).find("cluster.min_points"), std::string::npos) << message(o);
  o = {};
  o.max_gap_m = -1;
  EXPECT_NE(message(o).find("cluster.max_gap_m"), std::string::npos);
  o = {};
  o.max_radius_m = std::nan("");
  EXPECT_NE(message(o).find("cluster.max_radius_m"), std::string::npos);
  std::vector<Detection> out;
  EXPECT_THROW(cluster_returns({}, o, 0.0, out), InvalidInput);
}

/// The definition: in the map, in a free cell, farther than tol from every obstacle square.
bool brute_unexplained(const GridMap& m, Vec2 p, double tol) {
  const Cell c = m.world_to_cell(p);
  if (!m.in_bounds(c) || m.blocked(c)) return false;
  const double r = m.resolution();
  // The map's edge is an obstacle: a point within tol of the rectangle's boundary.
  const Vec2 lo = m.origin(), hi = lo + Vec2{m.width() * r, m.height() * r};
  if (std::min({p.x - lo.x, hi.x - p.x, p.y - lo.y, hi.y - p.y}) <= tol) return false;
  for (int y = 0; y < m.height(); ++y)
    for (int x = 0; x < m.width(); ++x) {
      if (!m.blocked(Cell{x, y})) continue;
      const Vec2 b{m.origin().x + x * r, m.origin().y + y * r};
      if (point_box_distance(p, b, b + Vec2{r, r}) <= tol) return false;
    }
  return true;
}

TEST(Clustering, UnexplainedReturnsEqualBruteForceOnRandomMaps) {
  Rng rng(4242);
  std::vector<ScanPoint> out;
  long kept = 0, total = 0;
  for (int trial = 0; trial < 60; ++trial) {
    const int w = static_cast<int>(rng.uniform_int(1, 25)), h = static_cast<int>(rng.uniform_int(1, 25));
    const double res = rng.uniform(0.05, 0.5);
    GridMap m(w, h, res, Vec2{rng.uniform(-2, 2), rng.uniform(-2, 2)});
    const double density = rng.uniform(0.0, 0.2);  // some maps with no obstacle at all
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x)
        if (rng.bernoulli(density)) m.set_blocked(Cell{x, y});
    const auto field = DistanceField::compute(m);
    const double tol = rng.bernoulli(0.2) ? 0.0 : rng.uniform(0.0, 3.0 * res);
    std::vector<ScanPoint> pts;
    for (int i = 0; i < 300; ++i) {
      // A little beyond the map on every side too.
      const Vec2 p{m.origin().x + rng.uniform(-0.1, 1.1) * w * res, m.origin().y + rng.uniform(-0.1, 1.1) * h * res};
      pts.push_back({p, static_cast<std::size_t>(i)});
    }
    unexplained_returns(pts, m, field, tol, out);
    std::size_t k = 0;
    for (const ScanPoint& sp : pts) {
      const bool want = brute_unexplained(m, sp.point, tol);
      const bool got = k < out.size() && out[k].beam == sp.beam;
      if (got) ++k;
      ASSERT_EQ(got, want) << "trial " << trial << " point (" << sp.point.x << ", " << sp.point.y << ") tol " << tol;
    }
    EXPECT_EQ(k, out.size());
    kept += static_cast<long>(out.size());
    total += static_cast<long>(pts.size());
  }
  // Both outcomes occur often enough for the comparison to mean something.
  EXPECT_GT(kept, total / 10);
  EXPECT_LT(kept, total * 9 / 10);
}

TEST(Clustering, UnexplainedReturnsRejectBadInput) {
  GridMap m(4, 4, 0.5);
  const auto field = DistanceField::compute(m);
  std::vector<ScanPoint> out;
  EXPECT_THROW(unexplained_returns({}, m, field, -0.1, out), InvalidInput);
  EXPECT_THROW(unexplained_returns({}, m, DistanceField::compute(GridMap(5, 4, 0.5)), 0.1, out), InvalidInput);
}

}  // namespace
}  // namespace chargenav
